#pragma once
// Wrapping of one straight path segment p1-p2 over a surface, in the wrap
// object's frame W, with OpenSim's semantics (WrapObject::wrapLine):
// return codes noWrap / insideRadius / wrapped / mandatoryWrap, quadrant
// constraints (wrap_axis, wrap_sign; sign 0 = "all"), tangent points r1, r2
// and the length of the path on the surface between them. Templated on the
// scalar so that lengths can be differentiated exactly (Dual).
//
// Geometry (written from the published geometry, not from OpenSim's code):
//  - ellipsoid (and sphere = equal semi-axes): the affine map u = p ./ s takes
//    the ellipsoid to the unit sphere and keeps tangency. The path lies in the
//    plane through the centre, p1 and p2 (a great circle of the unit sphere):
//    tangent points are exact in 3-D, the surface path is that planar section
//    (OpenSim's "hybrid" method also uses a planar section of the ellipsoid);
//    its length is integrated by 16-point Gauss-Legendre quadrature. For a
//    sphere this is the exact geodesic (great-circle arc).
//  - cylinder (axis z, infinite for the wrap, finite length for the "both
//    tangent points beyond the ends" test): exact helical geodesic from the
//    2-D tangents and the unrolled straight line.
//  - torus (axis z; ring radius R = outer_radius, tube radius = inner_radius):
//    as OpenSim's WrapTorus, the point of the ring circle closest to the line
//    is found, a cylinder of the tube radius tangent to the ring is placed
//    there and the path wraps over its side facing the hole ("+x"), i.e. the
//    path passes through the hole.
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "arm_models/holzbaur2005/spatial.h"
#include "arm_models/holzbaur2005/wrap_memory.h"

namespace fesarm {
namespace holz {

enum class WrapCode { NoWrap = 0, InsideRadius = 1, Wrapped = 2, Mandatory = 3 };

template <class T>
struct WrapHit {
  WrapCode code = WrapCode::NoWrap;
  V3<T> r1, r2;    // tangent points in W
  T arc_m = T(0.0);  // path length on the surface from r1 to r2
};

inline int dsign(double x) { return x >= 0.0 ? 1 : -1; }

namespace detail {
// cos and sin of the torus ring's 72 grid angles 2 pi k / 72 (wrap_torus's
// coarse search; computed once, the same values as evaluating them in place).
inline const std::array<std::array<double, 2>, 72>& torus_grid_cos_sin() {
  static const std::array<std::array<double, 2>, 72> t = [] {
    std::array<std::array<double, 2>, 72> r{};
    for (int k = 0; k < 72; ++k) {
      const double phi = 2.0 * M_PI * k / 72.0;
      r[static_cast<std::size_t>(k)] = {std::cos(phi), std::sin(phi)};
    }
    return r;
  }();
  return t;
}
// 16-point Gauss-Legendre nodes/weights on [-1, 1].
inline const double* gl16_nodes() {
  static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                              0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  return x;
}
inline const double* gl16_weights() {
  static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                              0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  return w;
}
}  // namespace detail

// Ellipsoid with semi-axes s (sphere: s = (r, r, r); is_sphere selects the
// sphere's return code).
// prev / chosen: the previous-wrap memory (wrap_memory.h; nullptr = stateless).
template <class T>
WrapHit<T> wrap_ellipsoid(const V3<T>& p1, const V3<T>& p2, const V3<double>& s, int wrap_axis, int wrap_sign,
                          bool is_sphere, const WrapBranch* prev = nullptr, WrapBranch* chosen = nullptr) {
  using std::acos; using std::atan2; using std::sqrt; using std::cos; using std::sin;
  WrapHit<T> h;
  const V3<double> inv(1.0 / s[0], 1.0 / s[1], 1.0 / s[2]);
  const V3<T> u1 = scaled(p1, inv), u2 = scaled(p2, inv);
  const T n1 = norm(u1), n2 = norm(u2);
  if (value_of(n1) < 1.0 || value_of(n2) < 1.0) { h.code = WrapCode::InsideRadius; return h; }
  // Does the segment cut the (unit) sphere?
  const V3<T> d = u2 - u1;
  const double A = value_of(dot(d, d)), B = 2.0 * value_of(dot(u1, d)), C = value_of(dot(u1, u1)) - 1.0;
  const double disc = B * B - 4.0 * A * C;
  bool cuts = false;
  if (disc > 0.0) {
    const double t1 = (-B - std::sqrt(disc)) / (2.0 * A), t2 = (-B + std::sqrt(disc)) / (2.0 * A);
    cuts = t1 > 0.0 && t1 < 1.0 && t2 > 0.0 && t2 < 1.0;
  }
  const bool constrained = wrap_sign != 0;
  // OpenSim: spheres and ellipsoids wrap only a segment that cuts them (also
  // when constrained: the quadrant then only picks the side); a sphere
  // returns "wrapped", an ellipsoid "mandatoryWrap".
  if (!cuts) return h;
  const WrapCode code = is_sphere ? WrapCode::Wrapped : WrapCode::Mandatory;
  // Great-circle plane through 0, u1, u2 (scaled space).
  V3<T> nrm = cross(u1, u2);
  if (value_of(norm(nrm)) < 1e-12 * value_of(n1 * n2)) {
    // u1, u2 collinear with the centre: any plane through the line; pick one.
    V3<T> e(T(1.0), T(0.0), T(0.0));
    if (std::fabs(value_of(u1[0])) > 0.9 * value_of(n1)) e = V3<T>(T(0.0), T(1.0), T(0.0));
    nrm = cross(u1, e);
  }
  nrm = normalized(nrm);
  const V3<T> e1 = (T(1.0) / n1) * u1;
  const V3<T> e2 = cross(nrm, e1);
  const T beta = atan2(dot(u2, e2), dot(u2, e1));  // angle of u2, in [0, pi]
  const T a1 = acos(T(1.0) / n1), a2 = acos(T(1.0) / n2);
  // Short way: from angle a1 up to beta - a2; long way: from -a1 down to beta + a2 - 2 pi.
  const T short_arc = beta - a1 - a2;
  const T long_arc = 2.0 * M_PI - beta - a1 - a2;
  bool use_short = value_of(short_arc) >= 0.0;
  if (constrained) {
    auto on_side = [&](const T& ang) {
      const V3<T> m = cos(ang) * e1 + sin(ang) * e2;  // scaled; sign preserved by the map
      return dsign(value_of(m[wrap_axis])) == wrap_sign;
    };
    const bool s_ok = value_of(short_arc) >= 0.0 && on_side(a1 + 0.5 * short_arc);
    const bool l_ok = on_side(-a1 - 0.5 * long_arc);
    if (s_ok && !l_ok) use_short = true;
    else if (l_ok && !s_ok) use_short = false;
    else if (!s_ok && !l_ok && value_of(short_arc) < 0.0) return h;
    // Previous-wrap memory: keep the way round of the last evaluation.
    if (prev && prev->direction > 0 && value_of(short_arc) >= 0.0) use_short = true;
    else if (prev && prev->direction < 0) use_short = false;
  } else if (!use_short) {
    return h;
  }
  if (chosen) chosen->direction = constrained ? (use_short ? 1 : -1) : 0;
  const T start = use_short ? a1 : -a1;
  const T sweep = use_short ? short_arc : -long_arc;  // signed angle from r1 to r2
  const V3<T> t1 = cos(start) * e1 + sin(start) * e2;
  const V3<T> t2 = cos(start + sweep) * e1 + sin(start + sweep) * e2;
  h.r1 = scaled(t1, s);
  h.r2 = scaled(t2, s);
  if (s[0] == s[1] && s[1] == s[2]) {
    h.arc_m = s[0] * (use_short ? short_arc : long_arc);
  } else {  // integrate |d/dphi (s .* (cos phi e1 + sin phi e2))| over the sweep
    const double* xg = detail::gl16_nodes();
    const double* wg = detail::gl16_weights();
    T sum = T(0.0);
    const T half = 0.5 * sweep, mid = start + half;
    for (int k = 0; k < 8; ++k) {
      for (int sg = -1; sg <= 1; sg += 2) {
        const T phi = mid + (sg * xg[k]) * half;
        const V3<T> tan = scaled((-sin(phi)) * e1 + cos(phi) * e2, s);
        sum = sum + wg[k] * norm(tan);
      }
    }
    h.arc_m = sum * (use_short ? half : -half);
  }
  h.code = code;
  return h;
}

// Sphere of radius R at the origin with OpenSim's rules (WrapSphere::wrapLine,
// opensim-core commit 028e9df; in fesarm's words, docs/holzbaur2005.md
// "Sphere"): only a segment that cuts the sphere wraps (also when
// constrained). The path lies in the plane through p1, p2 and the centre;
// from each end point two tangent points r_a, r_b. Unconstrained, or with both
// ends on the active side: the pair closest together (the short way round).
// Otherwise (an end on the inactive side): of each end's two tangent points
// the one facing most along -(p1 + p2) (the far side of the sphere seen from
// the two ends); if the path then enters the sphere against the active
// direction ((r1 - p1) + (r2 - p2) has a negative component along it) both are
// exchanged for the other two; and if the tangent points' outward directions
// oppose that entry direction ((r1 + r2) . ((r1 - p1) + (r2 - p2)) < 0) OpenSim
// takes the "far side" and signs the arc negative: the surface length is
// -R (2 pi - angle(r1, r2)), so the path is then shorter than the straight
// line (OpenSim's arithmetic, reproduced; see docs). The two tangent points
// are chosen independently, so the path need not be tangent-continuous.
// Returns "mandatory" when an end lies on the active side, else "wrapped".
template <class T>
WrapHit<T> wrap_sphere(const V3<T>& p1, const V3<T>& p2, double R, int wrap_axis, int wrap_sign) {
  using std::acos; using std::asin; using std::sqrt; using std::cos; using std::sin;
  WrapHit<T> h;
  const T n1 = norm(p1), n2 = norm(p2);
  if (value_of(n1) < R || value_of(n2) < R) { h.code = WrapCode::InsideRadius; return h; }
  const V3<T> d = p2 - p1;
  const double A = value_of(dot(d, d)), B = 2.0 * value_of(dot(p1, d)), C = value_of(dot(p1, p1)) - R * R;
  const double disc = B * B - 4.0 * A * C;
  if (!(disc > 0.0)) return h;
  const double t1 = (-B - std::sqrt(disc)) / (2.0 * A), t2 = (-B + std::sqrt(disc)) / (2.0 * A);
  if (!(t1 > 0.0 && t1 < 1.0 && t2 > 0.0 && t2 < 1.0)) return h;
  const V3<T> hp = cross(normalized(p1 - p2), normalized(p2));
  if (value_of(norm(hp)) < 1e-5) return wrap_ellipsoid(p1, p2, V3<double>(R, R, R), wrap_axis, wrap_sign, true);
  const V3<T> n = normalized(hp);
  auto tangents = [&](const V3<T>& p, const T& rho, V3<T>& ra, V3<T>& rb) {
    const V3<T> y = (T(-1.0) / rho) * p;  // towards the centre
    const V3<T> z = cross(n, y);
    const T a = asin(R / rho);
    const T L = rho * cos(a);
    ra = p + L * (cos(a) * y + sin(a) * z);
    rb = p + L * (cos(a) * y - sin(a) * z);
  };
  V3<T> r1a, r1b, r2a, r2b;
  tangents(p1, n1, r1a, r1b);
  tangents(p2, n2, r2a, r2b);
  const V3<double> u1a = normalized(value_of(r1a)), u1b = normalized(value_of(r1b));
  const V3<double> u2a = normalized(value_of(r2a)), u2b = normalized(value_of(r2b));
  // The pair closest together.
  const double j1 = dot(u1a, u2a), j2 = dot(u1a, u2b), j3 = dot(u1b, u2a), j4 = dot(u1b, u2b);
  bool first_a, second_a;
  if (j1 > j2 && j1 > j3 && j1 > j4) { first_a = true; second_a = true; }
  else if (j2 > j3 && j2 > j4) { first_a = true; second_a = false; }
  else if (j3 > j4) { first_a = false; second_a = true; }
  else { first_a = false; second_a = false; }
  bool far_side = false;
  WrapCode code = WrapCode::Wrapped;
  if (wrap_sign != 0) {
    const int s1 = dsign(value_of(p1[wrap_axis])), s2 = dsign(value_of(p2[wrap_axis]));
    if (s1 == wrap_sign || s2 == wrap_sign) code = WrapCode::Mandatory;  // the segment cuts the sphere
    if (s1 != wrap_sign || s2 != wrap_sign) {
      const V3<double> toward = normalized(-1.0 * value_of(p1 + p2));
      first_a = dot(u1a, toward) > dot(u1b, toward);
      second_a = dot(u2a, toward) > dot(u2b, toward);
      auto entry = [&](bool fa, bool sa) {
        return (value_of(fa ? r1a : r1b) - value_of(p1)) + (value_of(sa ? r2a : r2b) - value_of(p2));
      };
      if (entry(first_a, second_a)[wrap_axis] * wrap_sign < 0.0) {
        first_a = !first_a;
        second_a = !second_a;
      }
      const V3<double> out = value_of(first_a ? r1a : r1b) + value_of(second_a ? r2a : r2b);
      far_side = dot(out, entry(first_a, second_a)) < 0.0;
    }
  }
  h.r1 = first_a ? r1a : r1b;
  h.r2 = second_a ? r2a : r2b;
  T c = dot(h.r1, h.r2) * (1.0 / (R * R));
  if (value_of(c) > 1.0) c = T(1.0);
  if (value_of(c) < -1.0) c = T(-1.0);
  const T angle = acos(c);
  h.arc_m = far_side ? T(0.0) - R * (2.0 * M_PI - angle) : R * angle;
  h.code = code;
  return h;
}

namespace detail {
// 16-point Gauss-Legendre sum of |s .* rho (-sin phi e1 + cos phi e2)| at
// phi = mid + x_k half (wrap_over_plane's section length, before the factor
// half). Generic scalar: evaluated in T.
template <class T>
T gl16_section_sum(const T& mid, const T& half, const T& rho, const V3<T>& e1, const V3<T>& e2, const V3<double>& s) {
  using std::sin; using std::cos;
  const double* xg = gl16_nodes();
  const double* wg = gl16_weights();
  T sum = T(0.0);
  for (int k = 0; k < 8; ++k) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const T phi = mid + (sgn * xg[k]) * half;
      sum = sum + wg[k] * norm(scaled(rho * ((-sin(phi)) * e1 + cos(phi) * e2), s));
    }
  }
  return sum;
}
// First derivatives (Dual<double, N>): the value by the same double
// operations as the generic sum (bit-identical), the derivatives by the chain
// rule through six scalars: with a = |s.*e1|^2, b = (s.*e1).(s.*e2),
// c = |s.*e2|^2, the integrand is f = rho sqrt(Q), Q = a S^2 - 2 b S C + c C^2
// (S, C = sin, cos phi), so df = sqrt(Q) drho + rho / (2 sqrt(Q)) (S^2 da -
// 2 S C db + C^2 dc + Q' (dmid + x dhalf)), Q' = dQ/dphi; the nodes run in
// double and the N-vectors are combined once.
template <int N>
Dual<double, N> gl16_section_sum(const Dual<double, N>& mid, const Dual<double, N>& half, const Dual<double, N>& rho,
                                 const V3<Dual<double, N>>& e1, const V3<Dual<double, N>>& e2, const V3<double>& s) {
  using D = Dual<double, N>;
  const double* xg = gl16_nodes();
  const double* wg = gl16_weights();
  const V3<D> se1 = scaled(e1, s), se2 = scaled(e2, s);
  const D a = dot(se1, se1), b = dot(se1, se2), c = dot(se2, se2);
  const V3<double> e1v = value_of(e1), e2v = value_of(e2);
  const double midv = mid.v, halfv = half.v, rhov = rho.v;
  double sum = 0.0, k_rho = 0.0, k_a = 0.0, k_b = 0.0, k_c = 0.0, k_mid = 0.0, k_half = 0.0;
  for (int k = 0; k < 8; ++k) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const double x = sgn * xg[k];
      const double phi = midv + x * halfv;
      const double S = std::sin(phi), C = std::cos(phi);
      sum = sum + wg[k] * norm(scaled(rhov * ((-S) * e1v + C * e2v), s));
      const double Q = a.v * S * S - 2.0 * b.v * S * C + c.v * C * C;
      const double sq = std::sqrt(Q);
      const double g = wg[k] * rhov / (2.0 * sq);
      const double dQ = 2.0 * (a.v - c.v) * S * C - 2.0 * b.v * (C * C - S * S);
      k_rho += wg[k] * sq;
      k_a += g * S * S;
      k_b -= 2.0 * g * S * C;
      k_c += g * C * C;
      k_mid += g * dQ;
      k_half += g * dQ * x;
    }
  }
  D r(sum);
  for (int i = 0; i < N; ++i)
    r.d[static_cast<std::size_t>(i)] = k_rho * rho.d[i] + k_a * a.d[i] + k_b * b.d[i] + k_c * c.d[i] +
                                       k_mid * mid.d[i] + k_half * half.d[i];
  return r;
}
}  // namespace detail

namespace detail {
// The path of p1-p2 (scaled: u1, u2 outside the unit sphere) over the
// ellipsoid of semi-axes s, in the plane through u1, u2 and the surface point
// cu (scaled, on the unit sphere), over cu's side of the chord. Under
// u = p ./ s the plane's section is a small circle, where the tangents are
// 2-D; the surface path is the section's arc, its length in real space by
// 16-point Gauss-Legendre quadrature. ok = false if the plane is undefined.
template <class T>
WrapHit<T> wrap_over_plane(const V3<T>& u1, const V3<T>& u2, const V3<T>& cu, const V3<double>& s, bool& ok) {
  using std::acos; using std::atan2; using std::sqrt; using std::cos; using std::sin;
  WrapHit<T> h;
  V3<T> nrm = cross(u2 - u1, cu - u1);
  ok = value_of(norm(nrm)) >= 1e-12;
  if (!ok) return h;
  nrm = normalized(nrm);
  const T dist = dot(nrm, u1);
  const V3<T> cc = dist * nrm;
  const T rho = sqrt(T(1.0) - dist * dist);
  const V3<T> e1 = normalized(cu - cc);
  const V3<T> e2 = cross(nrm, e1);
  const V3<T> w1 = u1 - cc, w2 = u2 - cc;
  const T th1 = atan2(dot(w1, e2), dot(w1, e1)), th2 = atan2(dot(w2, e2), dot(w2, e1));
  const T a1 = acos(rho / norm(w1)), a2 = acos(rho / norm(w2));
  const double sg = value_of(th1) >= 0.0 ? 1.0 : -1.0;
  const T phi1 = th1 - sg * a1, phi2 = th2 + sg * a2;
  T mag = sg * (phi1 - phi2);
  // Just after engagement the tangent points nearly coincide; rounding can
  // make the arc slightly negative: that is a zero arc, not a full turn.
  if (value_of(mag) < 0.0 && value_of(mag) > -1e-6) mag = T(0.0) * mag;
  while (value_of(mag) < 0.0) mag = mag + 2.0 * M_PI;
  while (value_of(mag) >= 2.0 * M_PI) mag = mag - 2.0 * M_PI;
  const T sweep = -sg * mag;
  h.r1 = scaled(cc + rho * (cos(phi1) * e1 + sin(phi1) * e2), s);
  h.r2 = scaled(cc + rho * (cos(phi1 + sweep) * e1 + sin(phi1 + sweep) * e2), s);
  const T half = 0.5 * sweep, mid = phi1 + half;
  h.arc_m = gl16_section_sum(mid, half, rho, e1, e2, s) * (0.5 * mag);
  h.code = WrapCode::Mandatory;
  return h;
}

}  // namespace detail

namespace detail {
// Newton steps in T after convergence in double: one carries exact first
// derivatives (Dual), two exact second derivatives (nested Dual).
template <class T, class = void>
struct is_nested_dual : std::false_type {};
template <class T>
struct is_nested_dual<T, std::void_t<decltype(std::declval<T>().v.v)>> : std::true_type {};
template <class T>
constexpr int newton_steps_for_derivatives() { return is_nested_dual<T>::value ? 2 : 1; }
}  // namespace detail

namespace detail {
// Closest point of the ellipsoid surface sum (c_i / s_i)^2 = 1 to a point x
// inside or outside it: c_i = x_i s_i^2 / (s_i^2 + t) with t the root of
// g(t) = sum (s_i x_i / (s_i^2 + t))^2 - 1 on (-s_min^2, inf), where g is
// decreasing (one root; t > 0 outside, t < 0 inside). keep >= 0 solves the
// planar case instead: c_keep = x_keep, the other two on the ellipse section
// x_keep = const. Newton in double to convergence, then two Newton steps in T
// (implicit function theorem: first and second derivatives of t exact).
// The multiplier t of closest_on_ellipsoid at the point xv, by Newton in
// double to convergence (warm: start value, overwritten with the root).
inline double closest_multiplier(const V3<double>& xv, const V3<double>& s, int keep, double* warm) {
  double smin2 = 1e300, rhs = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (i == keep) { rhs -= (xv[i] / s[i]) * (xv[i] / s[i]); continue; }
    smin2 = std::min(smin2, s[i] * s[i]);
  }
  auto g_value = [&](double t, double& dg) {
    double g = -rhs;
    dg = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (i == keep) continue;
      const double den = s[i] * s[i] + t;
      const double q = s[i] * xv[i] / den;
      g += q * q;
      dg -= 2.0 * q * q / den;
    }
    return g;
  };
  double t = warm && *warm > -smin2 ? *warm : 0.0;
  for (int it = 0; it < 100; ++it) {
    double dg = 0.0;
    const double g = g_value(t, dg);
    if (!(dg < 0.0)) break;
    double next = t - g / dg;
    if (next <= -smin2) next = 0.5 * (t - smin2);
    const double step = next - t;
    t = next;
    if (std::fabs(step) <= 1e-15 * (smin2 + std::fabs(t))) break;
  }
  if (warm) *warm = t;
  return t;
}

template <class T>
V3<T> closest_on_ellipsoid(const V3<T>& x, const V3<double>& s, int keep = -1, double* warm = nullptr) {
  const double t = closest_multiplier(value_of(x), s, keep, warm);
  T tT = T(t);
  if (!std::is_same<T, double>::value) {
    T rhsT = T(1.0);
    if (keep >= 0) rhsT = rhsT - (x[keep] * (1.0 / s[keep])) * (x[keep] * (1.0 / s[keep]));
    for (int it = 0; it < newton_steps_for_derivatives<T>(); ++it) {
      T g = T(0.0) - rhsT, dg = T(0.0);
      for (int i = 0; i < 3; ++i) {
        if (i == keep) continue;
        const T den = s[i] * s[i] + tT;
        const T q = (s[i] * x[i]) / den;
        g = g + q * q;
        dg = dg - 2.0 * q * q / den;
      }
      tT = tT - g / dg;
    }
  }
  V3<T> c;
  for (int i = 0; i < 3; ++i) c[i] = i == keep ? x[i] : x[i] * (s[i] * s[i]) / (s[i] * s[i] + tT);
  return c;
}

// First derivatives (Dual<double, N>): the values by the same double
// operations as the generic one Newton step in T (bit-identical), the
// derivatives by the implicit function theorem at the root t of g(t, x) = 0:
// dt = -(dg/dx . dx) / (dg/dt), dc_i = (s_i^2 dx_i - c_i dt) / (s_i^2 + t).
template <int N>
V3<Dual<double, N>> closest_on_ellipsoid(const V3<Dual<double, N>>& x, const V3<double>& s, int keep = -1,
                                         double* warm = nullptr) {
  using D = Dual<double, N>;
  const V3<double> xv = value_of(x);
  const double t = closest_multiplier(xv, s, keep, warm);
  double rhs = 1.0;
  if (keep >= 0) rhs = rhs - (xv[keep] * (1.0 / s[keep])) * (xv[keep] * (1.0 / s[keep]));
  double g = 0.0 - rhs, dg = 0.0;
  std::array<double, 3> gx{};  // dg/dx_i at t
  for (int i = 0; i < 3; ++i) {
    if (i == keep) { gx[static_cast<std::size_t>(i)] = 2.0 * (xv[i] * (1.0 / s[i])) * (1.0 / s[i]); continue; }
    const double den = s[i] * s[i] + t;
    const double q = (s[i] * xv[i]) / den;
    g = g + q * q;
    dg = dg - 2.0 * q * q / den;
    gx[static_cast<std::size_t>(i)] = 2.0 * q * s[i] / den;
  }
  const double t1 = t - g / dg;
  std::array<double, N> dt{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < N; ++j) dt[static_cast<std::size_t>(j)] -= gx[static_cast<std::size_t>(i)] * x[i].d[j] / dg;
  V3<D> c;
  for (int i = 0; i < 3; ++i) {
    if (i == keep) { c[i] = x[i]; continue; }
    const double ss = s[i] * s[i];
    const double den1 = ss + t1;
    D ci((xv[i] * ss) / den1);
    for (int j = 0; j < N; ++j)
      ci.d[static_cast<std::size_t>(j)] = (ss * x[i].d[j] - ci.v * dt[static_cast<std::size_t>(j)]) / den1;
    c[i] = ci;
  }
  return c;
}

// Trust in the fan's mean direction on a spheroid or sphere (fan_direction):
// full above a mean length of kFanTrustTo, none below kFanTrustFrom. The
// direction of a mean of unit vectors of length |m| turns by ~e / |m| when one
// blade changes by e: 0.3 / 0.1 = an amplification of 3 / 10 (not fitted).
constexpr double kFanTrustFrom = 0.1, kFanTrustTo = 0.3;

// The mean direction of OpenSim's "fan" (hybrid method): from each point x
// of the chord r1-r2 the unit vector to its closest surface point, averaged
// over the chord (OpenSim sums 298 equally spaced samples; fesarm integrates
// the same mean by Gauss-Legendre quadrature). Where the closest point is
// ill-conditioned the integrand changes fast, and fixed nodes would make the
// quadrature (and the path) jitter as the chord moves; so the chord is split
// at its point t* nearest the ellipsoid's medial set, and:
//  - three different semi-axes: the medial set is a region of the plane of
//    the smallest semi-axis, where the closest point jumps: split where the
//    chord crosses that plane, Gauss-Legendre on each side;
//  - a spheroid or a sphere: the medial set is the symmetry axis (the
//    centre): near it the integrand varies on the scale of the chord's
//    distance delta from it, like 1 / sqrt(delta^2 + v^2 tau^2) in tau = t - t*;
//    the substitution tau = (delta / v) sinh(w) makes that smooth in w, and
//    Gauss-Legendre runs in w on each side of t*.
template <class T>
V3<T> fan_direction(const V3<T>& r1, const V3<T>& r2, const V3<double>& s) {
  using std::asinh; using std::sinh; using std::cosh; using std::sqrt;
  // 6-point Gauss-Legendre per piece (nodes +-x, weights w).
  static const double xg[3] = {0.2386191860831969, 0.6612093864662645, 0.9324695142031521};
  static const double wg[3] = {0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  V3<T> sum(T(0.0), T(0.0), T(0.0));
  const V3<T> d = r2 - r1;
  double warm = 0.0;  // Newton start: the previous node's multiplier
  auto blade = [&](const T& tt, const T& weight) {
    const V3<T> x = r1 + tt * d;
    const V3<T> v = closest_on_ellipsoid(x, s, -1, &warm) - x;
    sum = sum + weight * normalized(v);
  };
  auto gl = [&](const T& ta, const T& tb) {  // plain Gauss-Legendre on [ta, tb]
    const T half = 0.5 * (tb - ta), mid = 0.5 * (ta + tb);
    for (int k = 0; k < 3; ++k)
      for (int sg = -1; sg <= 1; sg += 2) blade(mid + (sg * xg[k]) * half, wg[k] * half);
  };
  // Which axes are equal: the distinct one of a spheroid (axis of symmetry), all equal: sphere.
  const bool e01 = s[0] == s[1], e12 = s[1] == s[2], e02 = s[0] == s[2];
  const bool sphere = e01 && e12;
  int sym = -1;  // spheroid: the symmetry axis (the medial axis lies on it only if it is the longest)
  if (!sphere) {
    if (e01) sym = 2; else if (e12) sym = 0; else if (e02) sym = 1;
  }
  const bool axis_medial = sphere || (sym >= 0 && s[sym] > s[(sym + 1) % 3]);
  if (axis_medial) {
    // Distance of the chord from the axis (sphere: from the centre) and the nearest point.
    V3<T> a = r1, dd = d;
    if (!sphere) { a[sym] = T(0.0); dd[sym] = T(0.0); }
    const T v2 = dot(dd, dd);
    const double v2v = value_of(v2);
    if (v2v > 0.0) {
      const T ts = (T(0.0) - dot(a, dd)) / v2;
      const V3<T> foot = a + ts * dd;
      T delta = sqrt(dot(foot, foot) + 1e-24);
      const T v = sqrt(v2);
      const T wa = asinh((T(0.0) - ts) * v / delta), wb = asinh((T(1.0) - ts) * v / delta);
      auto sinh_piece = [&](const T& w0, const T& w1) {
        const T half = 0.5 * (w1 - w0), mid = 0.5 * (w0 + w1);
        for (int k = 0; k < 3; ++k)
          for (int sg = -1; sg <= 1; sg += 2) {
            const T w = mid + (sg * xg[k]) * half;
            blade(ts + (delta / v) * sinh(w), (wg[k] * half) * (delta / v) * cosh(w));
          }
      };
      const double tsv = value_of(ts);
      if (tsv > 0.0 && tsv < 1.0) { sinh_piece(wa, T(0.0)); sinh_piece(T(0.0), wb); }
      else sinh_piece(wa, wb);
      // fesarm's deviation (issue 22, docs/holzbaur2005.md "Ellipsoid c1"):
      // blades either side of the medial axis point opposite ways, so where
      // the chord passes close to the axis their mean nearly cancels and its
      // direction turns over the ellipsoid's end within micrometres of chord
      // motion. Below a mean length of kFanTrustTo the direction is blended
      // (smoothstep in the length, no fan at kFanTrustFrom) towards the
      // blade at the chord's point nearest the axis, foot / delta: the side
      // the line passes (the short way round), which changes only where the
      // line meets the axis, where both sides are mirror images (equal length).
      const T len = norm(sum);
      if (value_of(len) < kFanTrustTo) {
        const V3<T> side = (T(1.0) / delta) * foot;
        if (value_of(len) <= kFanTrustFrom) return side;
        const T x = (len - kFanTrustFrom) * (1.0 / (kFanTrustTo - kFanTrustFrom));
        const T g = x * x * (3.0 - 2.0 * x);
        return normalized((g / len) * sum + (T(1.0) - g) * side);
      }
      return normalized(sum);
    }
  }
  int kmin = 0;
  for (int i = 1; i < 3; ++i) if (s[i] < s[kmin]) kmin = i;
  const double den = value_of(d[kmin]);
  // Three different semi-axes, or an oblate spheroid (medial disk): split at the smallest axis's plane.
  if (!sphere && std::fabs(den) > 0.0) {
    const double tv = -value_of(r1[kmin]) / den;
    if (tv > 1e-9 && tv < 1.0 - 1e-9) {
      const T split = (T(0.0) - r1[kmin]) / d[kmin];
      gl(T(0.0), split);
      gl(split, T(1.0));
      return normalized(sum);
    }
  }
  gl(T(0.0), T(1.0));
  return normalized(sum);
}
}  // namespace detail

// OpenSim's hybrid estimate of the wrapping plane's surface point c1
// (WrapEllipsoid::wrapLine, opensim-core commit 04da5ac; rule in fesarm's
// words, docs/holzbaur2005.md "Ellipsoid c1"): the chord r1-r2 the segment
// cuts from the ellipsoid, the semi-axis k most parallel to the line (mu_k =
// its direction cosine), and
//  - the axial ("Frans") estimate: the point where the line crosses the
//    principal plane x_k = 0 (chord fraction t_k), its closest point on that
//    central ellipse section; trusted fully for mu_k >= 0.9, faded out for
//    mu_k -> 0.7073 (45 deg) and when t_k comes within 0.3 of a chord end;
//  - the fan estimate: from the chord midpoint one mean semi-axis
//    ((s_x + s_y + s_z)/3) along the fan's mean direction, its closest point;
//  - in between, the closest point of the linear blend of the two (weight of
//    the axial estimate (mu_k - 0.7073)/(0.9 - 0.7073)).
// A constrained quadrant takes a c1 on the inactive side over to the active
// side: mirrored when the axial estimate decides alone, moved onto the
// quadrant's boundary plane when the fan does, in proportion in between
// (then projected back onto the surface).
constexpr double kHybridMuFan = 0.7073, kHybridMuAxial = 0.9, kHybridEndFade = 0.3;

template <class T>
V3<T> hybrid_c1(const V3<T>& r1, const V3<T>& r2, const V3<double>& s, int wrap_axis, int wrap_sign) {
  const V3<T> d = r2 - r1;
  const V3<T> dn = normalized(d);
  V3<T> mu;
  for (int i = 0; i < 3; ++i) mu[i] = value_of(dn[i]) >= 0.0 ? dn[i] : T(0.0) - dn[i];
  int k = 0;
  for (int i = 1; i < 3; ++i) if (value_of(mu[i]) > value_of(mu[k])) k = i;
  const double dk = value_of(d[k]);
  const bool crosses = std::fabs(dk) > 0.0;
  const T tk = crosses ? (T(0.0) - r1[k]) / d[k] : T(-1.0);
  T mu_eff = mu[k];
  if (value_of(mu[k]) > kHybridMuFan) {
    const double tv = value_of(tk);
    T fade = T(1.0);
    if (tv < 0.0 || tv > 1.0) fade = T(0.0);
    else if (tv < kHybridEndFade) fade = tk * (1.0 / kHybridEndFade);
    else if (tv > 1.0 - kHybridEndFade) fade = (T(1.0) - tk) * (1.0 / kHybridEndFade);
    if (value_of(fade) < 1.0) mu_eff = kHybridMuFan + fade * (mu[k] - kHybridMuFan);
  }
  const bool axial = value_of(mu_eff) > kHybridMuFan;
  const bool fan = value_of(mu_eff) < kHybridMuAxial;
  V3<T> c1;
  if (axial) c1 = detail::closest_on_ellipsoid(r1 + tk * d, s, k);
  if (fan) {
    const V3<T> v = detail::fan_direction(r1, r2, s);
    const double reach = (s[0] + s[1] + s[2]) / 3.0;
    const V3<T> c_fan = detail::closest_on_ellipsoid(0.5 * (r1 + r2) + reach * v, s);
    if (!axial) {
      c1 = c_fan;
    } else {
      const T w_axial = (mu_eff - kHybridMuFan) * (1.0 / (kHybridMuAxial - kHybridMuFan));
      c1 = detail::closest_on_ellipsoid(w_axial * c1 + (1.0 - w_axial) * c_fan, s);
    }
  }
  // A c1 on the inactive side of a quadrant-constrained ellipsoid is
  // mirrored across the constraint plane. OpenSim then scales the mirrored
  // coordinate by the axial weight (a fan-only c1 lands on the plane) and
  // projects back to the surface; fesarm's deviation (issue 22,
  // docs/holzbaur2005.md "Ellipsoid c1", fifth session) keeps the plain
  // mirror: on a thin ellipsoid (delt3hum) that plane contains the long axis,
  // so the projection's side was decided by a coordinate of micrometres and
  // c1 jumped between sides (moment arms of metres in the continuity guard).
  if (wrap_sign != 0 && dsign(value_of(c1[wrap_axis])) != wrap_sign) c1[wrap_axis] = T(0.0) - c1[wrap_axis];
  return c1;
}

// Ellipsoid wrapping on a wrapping plane through p1 and p2 (OpenSim's
// construction): the plane through p1, p2 and the surface point c1 of
// OpenSim's hybrid method (hybrid_c1), the path tangent within that plane
// and over c1's side of the chord (for a quadrant-constrained ellipsoid
// OpenSim reaches the same arc by its "wrong-way" test, which sends the path
// round the far side when the short arc would double back at a tangent
// point).
template <class T>
WrapHit<T> wrap_ellipsoid_plane(const V3<T>& p1, const V3<T>& p2, const V3<double>& s, int wrap_axis, int wrap_sign,
                                const WrapBranch* prev = nullptr, WrapBranch* chosen = nullptr) {
  using std::sqrt;
  WrapHit<T> h;
  const V3<double> inv(1.0 / s[0], 1.0 / s[1], 1.0 / s[2]);
  const V3<T> u1 = scaled(p1, inv), u2 = scaled(p2, inv);
  const T n1 = norm(u1), n2 = norm(u2);
  if (value_of(n1) < 1.0 || value_of(n2) < 1.0) { h.code = WrapCode::InsideRadius; return h; }
  const V3<T> d = u2 - u1;
  const double A = value_of(dot(d, d)), B = 2.0 * value_of(dot(u1, d)), C = value_of(dot(u1, u1)) - 1.0;
  const double disc = B * B - 4.0 * A * C;
  if (!(disc > 0.0)) return h;
  const double t1 = (-B - std::sqrt(disc)) / (2.0 * A), t2 = (-B + std::sqrt(disc)) / (2.0 * A);
  if (!(t1 > 0.0 && t1 < 1.0 && t2 > 0.0 && t2 < 1.0)) return h;
  // Chord ends (the line parameter is the same in both spaces), in T.
  const T A_T = dot(d, d), B_T = 2.0 * dot(u1, d), C_T = dot(u1, u1) - 1.0;
  const T root = sqrt(B_T * B_T - 4.0 * A_T * C_T);
  const T ta = (T(0.0) - B_T - root) / (2.0 * A_T), tb = (T(0.0) - B_T + root) / (2.0 * A_T);
  const V3<T> r1c = p1 + ta * (p2 - p1), r2c = p1 + tb * (p2 - p1);
  const T tm = 0.5 * (ta + tb);
  const V3<T> m_u = u1 + tm * d;  // the chord midpoint, scaled
  const bool constrained = wrap_sign != 0;
  V3<T> cu = scaled(hybrid_c1(r1c, r2c, s, wrap_axis, wrap_sign), inv);
  if (prev && prev->has_c1 && constrained) {
    // Previous-wrap memory (fesarm's option, not OpenSim's rule): c1 stays
    // on the side of the line it had; if the estimate turned over, c1 is the
    // surface point the other way from m_u.
    const V3<double> dv = normalized(value_of(d));
    const V3<double> w_now = value_of(cu) - value_of(m_u), w_prev = prev->c1_u - prev->m_u;
    const V3<double> n_now = w_now - dot(w_now, dv) * dv, n_prev = w_prev - dot(w_prev, dv) * dv;
    if (dot(n_now, n_prev) < 0.0) {
      const V3<T> dn = normalized(d);
      const V3<T> w = cu - m_u;
      const V3<T> e = T(-1.0) * normalized(w - dot(w, dn) * dn);
      const T me = dot(m_u, e);
      cu = m_u + (sqrt(me * me - dot(m_u, m_u) + 1.0) - me) * e;
    }
  }
  if (chosen && constrained) { chosen->has_c1 = true; chosen->c1_u = value_of(cu); chosen->m_u = value_of(m_u); }
  bool ok = false;
  h = detail::wrap_over_plane(u1, u2, cu, s, ok);
  if (!ok) {
    if (chosen) *chosen = WrapBranch{};
    return wrap_ellipsoid(p1, p2, s, wrap_axis, wrap_sign, false);
  }
  return h;
}

namespace detail {
// Axial (z) positions OpenSim's cylinder uses for its "both tangent points
// beyond the ends" test (WrapCylinder::wrapLine, as described in its
// comments: the preliminary tangent points are slid along their line of
// tangency, parallel to the axis, onto the plane through p1, p2 and the axis
// point nearest the point of the chord that divides it in the ratio of the
// radial distances rho1 : rho2). Geometry: that plane contains the axis point
// A = (0, 0, z_m), z_m = z1 + rho1/(rho1 + rho2) (z2 - z1), so on it
// z(x, y) = z_m - (n_x x + n_y y) / n_z with n its normal. A slid point is
// kept only when it lies axially between its own end and the other end
// (closer to the other end than its own end is) and within 10 m of its own
// end; otherwise the tangent point keeps its end's axial position. This is
// not the helix's tangent height (z1 + dz s1/H): for a path that approaches
// the cylinder steeply or from the far side the two differ by many radii,
// and with TMAJ_LAThum's 40 mm length the test decides engagement (issue 22).
// Values only: it is a branch decision, the wrapped length stays the helix.
inline void cylinder_end_test_axial(const V3<double>& p1, const V3<double>& p2, double rho1, double rho2, double r,
                                    double phi1, double phi2, double& z1_out, double& z2_out) {
  z1_out = p1[2];
  z2_out = p2[2];
  const double zm = p1[2] + rho1 / (rho1 + rho2) * (p2[2] - p1[2]);
  const V3<double> A(0.0, 0.0, zm);
  const V3<double> n = cross(normalized(p1 - A), normalized(p2 - A));
  const double nn = norm(n);
  if (!(nn > 0.0)) return;
  const V3<double> u = (1.0 / nn) * n;
  if (std::fabs(u[2]) < 5e-7) return;  // plane (nearly) parallel to the axis: no crossing within 10 m
  auto slide = [&](double phi, double z_own, double z_other) {
    const double zp = zm - (u[0] * r * std::cos(phi) + u[1] * r * std::sin(phi)) / u[2];
    if (std::fabs(zp - z_own) > 10.0) return z_own;
    return std::fabs(zp - z_other) < std::fabs(z_own - z_other) ? zp : z_own;
  };
  z1_out = slide(phi1, p1[2], p2[2]);
  z2_out = slide(phi2, p2[2], p1[2]);
}
}  // namespace detail

// Cylinder of radius r about the z axis, centred at z = 0, of length L.
// prev / chosen: the previous-wrap memory (wrap_memory.h; nullptr = stateless).
template <class T>
WrapHit<T> wrap_cylinder(const V3<T>& p1, const V3<T>& p2, double r, double L, int wrap_axis, int wrap_sign,
                         const WrapBranch* prev = nullptr, WrapBranch* chosen = nullptr) {
  using std::acos; using std::atan2; using std::sqrt; using std::cos; using std::sin;
  WrapHit<T> h;
  const T rho1 = sqrt(p1[0] * p1[0] + p1[1] * p1[1]);
  const T rho2 = sqrt(p2[0] * p2[0] + p2[1] * p2[1]);
  if (value_of(rho1) < r || value_of(rho2) < r) { h.code = WrapCode::InsideRadius; return h; }
  // Closest approach of the segment's 2-D line to the axis.
  const double dx = value_of(p2[0] - p1[0]), dy = value_of(p2[1] - p1[1]);
  const double dd = dx * dx + dy * dy;
  const double tc = dd > 0.0 ? -(value_of(p1[0]) * dx + value_of(p1[1]) * dy) / dd : 0.0;
  const double cx = value_of(p1[0]) + tc * dx, cy = value_of(p1[1]) + tc * dy;
  const bool cuts = (cx * cx + cy * cy) < r * r && tc > 0.0 && tc < 1.0;
  const bool constrained = wrap_sign != 0;
  WrapCode code = WrapCode::Wrapped;
  if (!constrained) {
    if (!cuts) return h;
    code = WrapCode::Mandatory;
  } else {
    const int s1 = dsign(value_of(p1[wrap_axis])), s2 = dsign(value_of(p2[wrap_axis]));
    if (s1 == wrap_sign || s2 == wrap_sign) {
      if (cuts) {
        code = WrapCode::Mandatory;
      } else {
        const double near_c = value_of(p1[wrap_axis]) + tc * (value_of(p2[wrap_axis]) - value_of(p1[wrap_axis]));
        if (s1 != s2 && dsign(near_c) != wrap_sign) code = WrapCode::Wrapped;
        else return h;
      }
    }
  }
  const T th1 = atan2(p1[1], p1[0]), th2 = atan2(p2[1], p2[0]);
  const T a1 = acos(r / rho1), a2 = acos(r / rho2);
  T delta = th2 - th1;  // in (-pi, pi]
  if (value_of(delta) > M_PI) delta = delta - 2.0 * M_PI;
  if (value_of(delta) <= -M_PI) delta = delta + 2.0 * M_PI;
  // Direction sigma = +1 (counter-clockwise) or -1; arc angle = sigma*delta - a1 - a2 (mod 2 pi).
  auto arc_for = [&](int sigma) {
    T a = sigma * delta - a1 - a2;
    if (value_of(a) < 0.0) a = a + 2.0 * M_PI;
    return a;
  };
  const T arc_p = arc_for(1), arc_m = arc_for(-1);
  int sigma = value_of(arc_p) <= value_of(arc_m) ? 1 : -1;
  const bool shortest_cuts = value_of(sigma > 0 ? arc_p : arc_m) <= M_PI;
  if (constrained) {
    // branch decisions on values (double: the same values as in T)
    const double th1v = value_of(th1), a1v = value_of(a1);
    auto on_side = [&](int sg) {
      const double arc = value_of(sg > 0 ? arc_p : arc_m);
      const double mid = th1v + sg * (a1v + 0.5 * arc);
      const V3<double> m(std::cos(mid), std::sin(mid), 0.0);
      return wrap_axis == 2 ? true : dsign(m[wrap_axis]) == wrap_sign;
    };
    // The path leaves p1 towards the active quadrant: of the two tangent
    // points from p1 (th1 + a1 counter-clockwise, th1 - a1 clockwise), the one
    // on the active side fixes the direction, also when that is the long way
    // round (a path approaching from the far side). Only when both or neither
    // are active does the side of the arc's midpoint decide.
    auto tangent_active = [&](double ang) {
      const V3<double> m(std::cos(ang), std::sin(ang), 0.0);
      return wrap_axis == 2 || dsign(m[wrap_axis]) == wrap_sign;
    };
    const bool r1_ccw = tangent_active(th1v + a1v), r1_cw = tangent_active(th1v - a1v);
    const bool p_ok = on_side(1), m_ok = on_side(-1);
    if (r1_ccw && !r1_cw) sigma = 1;
    else if (r1_cw && !r1_ccw) sigma = -1;
    else if (p_ok && !m_ok) sigma = 1;
    else if (m_ok && !p_ok) sigma = -1;
    if (prev && prev->direction != 0) sigma = prev->direction;  // previous-wrap memory
  } else if (!shortest_cuts) {
    return h;
  }
  const T arc = sigma > 0 ? arc_p : arc_m;
  const T phi1 = th1 + sigma * a1;
  const T phi2 = phi1 + sigma * arc;
  const T s1 = sqrt(rho1 * rho1 - r * r), s2 = sqrt(rho2 * rho2 - r * r);
  const T a = r * arc;
  const T H = s1 + a + s2;
  const T dz = p2[2] - p1[2];
  const T z1 = p1[2] + dz * (s1 / H), z2 = p1[2] + dz * ((s1 + a) / H);
  h.r1 = V3<T>(r * cos(phi1), r * sin(phi1), z1);
  h.r2 = V3<T>(r * cos(phi2), r * sin(phi2), z2);
  // OpenSim's end test: no wrap if both tangent points lie beyond the same or
  // opposite ends, judged at OpenSim's slid tangent points (see
  // detail::cylinder_end_test_axial), not at the helix's.
  const double half = 0.5 * L;
  double z1v = 0.0, z2v = 0.0;
  detail::cylinder_end_test_axial(value_of(p1), value_of(p2), value_of(rho1), value_of(rho2), r, value_of(phi1),
                                  value_of(phi2), z1v, z2v);
  if ((z1v < -half || z1v > half) && (z2v < -half || z2v > half)) return WrapHit<T>{};
  const T dzw = z2 - z1;
  h.arc_m = sqrt(a * a + dzw * dzw);
  h.code = code;
  if (chosen) chosen->direction = constrained ? sigma : 0;
  return h;
}

// Torus about the z axis: ring radius R, tube radius rt; wraps through the hole.
template <class T>
WrapHit<T> wrap_torus(const V3<T>& p1, const V3<T>& p2, double R, double rt, int wrap_axis, int wrap_sign) {
  using std::sqrt; using std::atan2; using std::cos; using std::sin;
  // Closest point of the ring circle to the infinite line p1 + u (p2 - p1):
  // minimise over the ring angle phi the distance of c(phi) to the line
  // (grid search, then Newton on the derivative; values only, then a few
  // Newton steps in T so that the derivatives of phi are exact).
  const V3<T> d = p2 - p1;
  const T dd = dot(d, d);
  double best = 0.0, fbest = 1e300;
  const std::array<std::array<double, 2>, 72>& grid = detail::torus_grid_cos_sin();
  const V3<double> pv = value_of(p1), dv = value_of(d);
  for (int k = 0; k < 72; ++k) {
    const double phi = 2.0 * M_PI * k / 72.0;
    const double cphi = grid[static_cast<std::size_t>(k)][0], sphi = grid[static_cast<std::size_t>(k)][1];
    double f = 0.0;
    {
      V3<double> c(R * cphi, R * sphi, 0.0);
      V3<double> w = c - pv;
      const double t = dot(w, dv) / dot(dv, dv);
      V3<double> e = w - t * dv;
      f = dot(e, e);
    }
    if (wrap_sign != 0) {
      const V3<double> c(cphi, sphi, 0.0);
      if (dsign(c[wrap_axis]) != wrap_sign) continue;
    }
    if (f < fbest) { fbest = f; best = phi; }
  }
  if (fbest == 1e300) return WrapHit<T>{};
  // Newton on g(phi) = d(dist2)/dphi / 2 = e . c' (e is normal to d), in
  // double to convergence; then newton_steps_for_derivatives<T>() steps in T
  // from the converged phi* (implicit function theorem: dphi/dp = -g_p / g_phi
  // at g = 0), whose value is reset to phi* so that the length is that of the
  // double search.
  const double ddv = dot(dv, dv);
  double phiv = best;
  int extra = 0;
  for (int it = 0; it < 40 && extra < 3; ++it) {
    const double cp = std::cos(phiv), sp = std::sin(phiv);
    const V3<double> c(R * cp, R * sp, 0.0);
    const V3<double> c1(-R * sp, R * cp, 0.0);
    const V3<double> c2(-R * cp, -R * sp, 0.0);
    const V3<double> w = c - pv;
    const V3<double> e = w - (dot(w, dv) / ddv) * dv;
    const V3<double> e1 = c1 - (dot(c1, dv) / ddv) * dv;
    const double g = dot(e, c1);
    const double H = dot(e1, c1) + dot(e, c2);
    if (!(H > 0.0)) break;
    const double step = g / H;
    phiv = phiv - step;
    if (std::fabs(step) < 1e-13) ++extra;
  }
  T phi = T(phiv);
  if (!std::is_same<T, double>::value) {
    for (int it = 0; it < detail::newton_steps_for_derivatives<T>(); ++it) {
      const T cp = cos(phi), sp = sin(phi);
      const V3<T> c(R * cp, R * sp, T(0.0));
      const V3<T> c1(-R * sp, R * cp, T(0.0));
      const V3<T> c2(-R * cp, -R * sp, T(0.0));
      const V3<T> w = c - p1;
      const V3<T> e = w - (dot(w, d) / dd) * d;
      const V3<T> e1 = c1 - (dot(c1, d) / dd) * d;
      const T H = dot(e1, c1) + dot(e, c2);
      if (!(value_of(H) > 0.0)) break;
      phi = phi - dot(e, c1) / H;
    }
    set_value(phi, phiv);
  }
  // Cylinder frame: origin c on the ring, x towards the torus axis, y = -z_torus, z = x cross y.
  const V3<T> c(R * cos(phi), R * sin(phi), T(0.0));
  const V3<T> x = V3<T>(-cos(phi), -sin(phi), T(0.0));
  const V3<T> y(T(0.0), T(0.0), T(-1.0));
  const V3<T> z = cross(x, y);
  auto to_cyl = [&](const V3<T>& p) { const V3<T> w = p - c; return V3<T>(dot(x, w), dot(y, w), dot(z, w)); };
  auto from_cyl = [&](const V3<T>& q) { return c + q[0] * x + q[1] * y + q[2] * z; };
  WrapHit<T> h = wrap_cylinder(to_cyl(p1), to_cyl(p2), rt, 1e3, 0, +1);
  if (h.code == WrapCode::Wrapped || h.code == WrapCode::Mandatory) {
    h.r1 = from_cyl(h.r1);
    h.r2 = from_cyl(h.r2);
  }
  return h;
}

}  // namespace holz
}  // namespace fesarm
