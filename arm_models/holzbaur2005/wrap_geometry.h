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
  const double* xg = gl16_nodes();
  const double* wg = gl16_weights();
  T sum = T(0.0);
  const T half = 0.5 * sweep, mid = phi1 + half;
  for (int k = 0; k < 8; ++k) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const T phi = mid + (sgn * xg[k]) * half;
      sum = sum + wg[k] * norm(scaled(rho * ((-sin(phi)) * e1 + cos(phi) * e2), s));
    }
  }
  h.arc_m = sum * (0.5 * mag);
  h.code = WrapCode::Mandatory;
  return h;
}

// Where the ray from m (inside the unit sphere) in the direction
// cos(psi) a + sin(psi) b leaves the unit sphere.
inline V3<double> apex_value(const V3<double>& m, const V3<double>& a, const V3<double>& b, double psi) {
  const V3<double> e = std::cos(psi) * a + std::sin(psi) * b;
  const double me = dot(m, e);
  return m + (std::sqrt(me * me - dot(m, m) + 1.0) - me) * e;
}

// Smooth step 0 -> 1 for x from 0 to 1 (C1).
template <class T>
T smooth_step(const T& x) {
  if (value_of(x) <= 0.0) return T(0.0);
  if (value_of(x) >= 1.0) return T(1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace detail

// Where ellipsoid wrapping blends from the shortest-plane estimate of c1 to
// the midpoint estimate (smooth steps; the smaller weight wins):
//  - D, the line's distance from the centre in scaled space (the chord
//    midpoint's |u|): shortest plane below kEllipsoidLineFrom, midpoint above
//    kEllipsoidLineTo;
//  - kappa = (s_min^2 + lambda) / s_min^2, the conditioning of the closest
//    point c_i = sv_i s_i^2 / (s_i^2 + lambda) (kappa -> 0 as the chord
//    midpoint approaches the ellipsoid's medial axis, where the closest point
//    jumps): shortest plane below kEllipsoidKappaFrom, midpoint above
//    kEllipsoidKappaTo.
// Chosen on the OpenSim tables (tests/holzbaur2005/test_opensim_reference.cpp;
// docs/holzbaur2005.md): DELT1 over DELT1hh agrees with OpenSim 3-8x better
// than with the midpoint alone, and the continuity guard finds no ellipsoid
// moment arm above 0.15 m (midpoint alone: up to 18.8 m for DELT3).
constexpr double kEllipsoidLineFrom = 0.0, kEllipsoidLineTo = 0.05;
constexpr double kEllipsoidKappaFrom = 0.2, kEllipsoidKappaTo = 0.5;

// Ellipsoid wrapping on a wrapping plane through p1 and p2 (OpenSim's
// construction): the plane through p1, p2 and a surface point c1, the path
// tangent within that plane and over c1's side. c1 is estimated as
//  - midpoint (OpenSim's "midpoint" method): the surface point closest to the
//    midpoint of the chord the segment cuts from the ellipsoid; a constrained
//    quadrant mirrors it onto the active side. It becomes ill-defined when the
//    line passes near the centre (the documented instability of the midpoint
//    method: the closest point to a point near the ellipsoid's medial axis
//    jumps, and on a thin ellipsoid the plane turns over: moment arms of
//    metres per radian). OpenSim's hybrid method blends in an axis-based
//    estimate there; its blend is not published in enough detail to
//    reproduce, so fesarm blends instead towards
//  - shortest plane: of the planes containing the line (with c1 on the
//    active side when constrained), the one giving the shortest path. Its
//    length is continuous in the posture and its derivative is the partial
//    derivative at the optimal plane (envelope theorem), so no spikes.
// The blend weight: see kEllipsoidLineFrom above.
// The plane's derivative with the posture is carried exactly to first order
// (one Newton step in T on dL/dpsi = 0).
template <class T>
WrapHit<T> wrap_ellipsoid_plane(const V3<T>& p1, const V3<T>& p2, const V3<double>& s, int wrap_axis, int wrap_sign,
                                const WrapBranch* prev = nullptr, WrapBranch* chosen = nullptr) {
  using std::sqrt; using std::cos; using std::sin;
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
  // Chord midpoint (the line parameter is the same in both spaces).
  const T tm = -dot(u1, d) / dot(d, d);
  const V3<T> sv = p1 + tm * (p2 - p1);
  const V3<T> m_u = u1 + tm * d;  // the same point, scaled: the foot of the centre on the line
  const bool constrained = wrap_sign != 0;
  V3<T> cu_mid, cu_short;
  // Closest surface point to the interior point sv: c_i = sv_i s_i^2 / (s_i^2 + lambda),
  // sum (c_i / s_i)^2 = 1, lambda in (-min s^2, 0]; Newton in T.
  const double smin2 = std::min(s[0] * s[0], std::min(s[1] * s[1], s[2] * s[2]));
  T lam = T(0.0);
  {
    int extra = 0;
    for (int it = 0; it < 60 && extra < 3; ++it) {
      T f = T(-1.0), df = T(0.0);
      for (int i = 0; i < 3; ++i) {
        const T den = s[i] * s[i] + lam;
        const T q = (s[i] * sv[i]) / den;
        f = f + q * q;
        df = df - 2.0 * q * q / den;
      }
      T next = lam - f / df;
      if (value_of(next) <= -smin2) next = 0.5 * (lam + (-smin2));
      const double step = std::fabs(value_of(next) - value_of(lam));
      lam = next;
      if (step < 1e-15 * smin2) ++extra;
    }
  }
  // Conditioning of the closest point: kappa -> 0 near the medial axis. The
  // weight is computed in T: its derivative is part of the path's.
  const T kappa = (smin2 + lam) * (1.0 / smin2);
  const T w_line = detail::smooth_step((norm(m_u) - kEllipsoidLineFrom) * (1.0 / (kEllipsoidLineTo - kEllipsoidLineFrom)));
  const T w_kappa = detail::smooth_step((kappa - kEllipsoidKappaFrom) * (1.0 / (kEllipsoidKappaTo - kEllipsoidKappaFrom)));
  const T w_mid_T = value_of(w_line) <= value_of(w_kappa) ? w_line : w_kappa;
  const double w_mid = value_of(w_mid_T);
  if (w_mid > 0.0) {
    V3<T> c1;
    for (int i = 0; i < 3; ++i) c1[i] = sv[i] * (s[i] * s[i]) / (s[i] * s[i] + lam);
    // Constrained quadrant: c1 on the inactive side is mirrored onto the
    // active side (the mirror image is on the surface: the ellipsoid is
    // symmetric about its principal planes). Moving it to the quadrant's
    // boundary plane instead, as fesarm did before issue 22, turns the plane
    // over when the path runs near the centre of a thin ellipsoid.
    if (constrained && dsign(value_of(c1[wrap_axis])) != wrap_sign) c1[wrap_axis] = -c1[wrap_axis];
    cu_mid = scaled(c1, inv);
  }
  if (w_mid < 1.0) {
    // Planes through the line: c1(psi) = the point where the ray from m_u in
    // the direction e(psi) = cos(psi) a + sin(psi) b (perpendicular to the
    // line) leaves the unit sphere. Basis from the coordinate axis least
    // parallel to the line (smooth in the posture).
    const V3<T> dn = normalized(d);
    const V3<double> dv = value_of(dn);
    int k = 0;
    for (int i = 1; i < 3; ++i) if (std::fabs(dv[i]) < std::fabs(dv[k])) k = i;
    V3<T> ek(T(0.0), T(0.0), T(0.0));
    ek[k] = T(1.0);
    const V3<T> a = normalized(ek - dn[k] * dn);
    const V3<T> b = cross(dn, a);
    auto apex = [](const V3<T>& m, const V3<T>& ea, const V3<T>& eb, const T& psi) {
      const V3<T> e = cos(psi) * ea + sin(psi) * eb;
      const T me = dot(m, e);
      return m + (sqrt(me * me - dot(m, m) + 1.0) - me) * e;
    };
    const V3<double> mv = value_of(m_u), av = value_of(a), bv = value_of(b), u1v = value_of(u1), u2v = value_of(u2);
    const V3<double> p1v = value_of(p1), p2v = value_of(p2);
    auto length_at = [&](double psi) {  // path length p1 -> r1 -> arc -> r2 -> p2 (m), 1e300 if not allowed
      const V3<double> c = detail::apex_value(mv, av, bv, psi);
      if (constrained && dsign(c[wrap_axis]) != wrap_sign) return 1e300;
      bool ok = false;
      const WrapHit<double> hv = detail::wrap_over_plane(u1v, u2v, c, s, ok);
      if (!ok) return 1e300;
      return norm(hv.r1 - p1v) + hv.arc_m + norm(p2v - hv.r2);
    };
    double best = 0.0, fbest = 1e300;
    const int grid = 36;
    for (int g = 0; g < grid; ++g) {
      const double psi = 2.0 * M_PI * g / grid;
      const double f = length_at(psi);
      if (f < fbest) { fbest = f; best = psi; }
    }
    if (fbest >= 1e300) return h;  // no allowed plane (cannot happen for a cutting segment)
    // Golden-section refinement around the best grid point.
    double lo = best - 2.0 * M_PI / grid, hi = best + 2.0 * M_PI / grid;
    const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    double f1 = length_at(x1), f2 = length_at(x2);
    for (int it = 0; it < 40; ++it) {
      if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - gr * (hi - lo); f1 = length_at(x1); }
      else { lo = x1; x1 = x2; f1 = f2; x2 = lo + gr * (hi - lo); f2 = length_at(x2); }
    }
    double psi_v = 0.5 * (lo + hi);
    const double dpsi = 1e-4;
    for (int it = 0; it < 2; ++it) {  // polish: Newton on dL/dpsi = 0 (central differences)
      const double gm = length_at(psi_v - dpsi), g0 = length_at(psi_v), gp = length_at(psi_v + dpsi);
      const double H2 = (gp - 2.0 * g0 + gm) / (dpsi * dpsi);
      if (!(gm < 1e300 && gp < 1e300 && H2 > 0.0)) break;
      const double step = (gp - gm) / (2.0 * dpsi) / H2;
      if (std::fabs(step) > dpsi) break;
      psi_v -= step;
    }
    T psi = T(psi_v);
    // One Newton step in T on dL/dpsi = 0 carries dpsi*/dq (implicit function
    // theorem); its value part is ~0. Skipped at a boundary of the allowed set.
    const double fm = length_at(psi_v - dpsi), f0 = length_at(psi_v), fp = length_at(psi_v + dpsi);
    const double H = (fp - 2.0 * f0 + fm) / (dpsi * dpsi);
    if (!std::is_same<T, double>::value && fm < 1e300 && fp < 1e300 && H > 0.0) {
      auto length_T = [&](const T& ps) {
        bool ok = false;
        const WrapHit<T> ht = detail::wrap_over_plane(u1, u2, apex(m_u, a, b, ps), s, ok);
        return norm(ht.r1 - p1) + ht.arc_m + norm(p2 - ht.r2);
      };
      // Two steps: the first carries the first derivatives of psi*, the
      // second (with the curvature in T) the second derivatives.
      for (int it = 0; it < 2; ++it) {
        const T lp = length_T(psi + dpsi), lm = length_T(psi - dpsi);
        const T g = (lp - lm) * (1.0 / (2.0 * dpsi));
        const T Hd = it == 0 ? T(H) : (lp - 2.0 * length_T(psi) + lm) * (1.0 / (dpsi * dpsi));
        psi = psi - g / Hd;
      }
    } else if (!std::is_same<T, double>::value && constrained && (fm >= 1e300) != (fp >= 1e300)) {
      // The shortest allowed plane is on the quadrant's boundary: apex[axis] = 0
      // there; find it and carry its derivative (one Newton step in T).
      double in = psi_v, out = fm >= 1e300 ? psi_v - dpsi : psi_v + dpsi;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (in + out);
        if (dsign(detail::apex_value(mv, av, bv, mid)[wrap_axis]) == wrap_sign) in = mid; else out = mid;
      }
      const double eps = 1e-6;
      const double slope = (detail::apex_value(mv, av, bv, in + eps)[wrap_axis] -
                            detail::apex_value(mv, av, bv, in - eps)[wrap_axis]) / (2.0 * eps);
      if (std::fabs(slope) > 1e-12) {
        psi = T(in);
        for (int it = 0; it < 2; ++it) {
          const T sl = it == 0 ? T(slope)
                               : (apex(m_u, a, b, psi + eps)[wrap_axis] - apex(m_u, a, b, psi - eps)[wrap_axis]) * (1.0 / (2.0 * eps));
          psi = psi - apex(m_u, a, b, psi)[wrap_axis] / sl;
        }
      }
    }
    cu_short = apex(m_u, a, b, psi);
  }
  V3<T> cu;
  if (w_mid >= 1.0) cu = cu_mid;
  else if (w_mid <= 0.0) cu = cu_short;
  else cu = normalized(w_mid_T * cu_mid + (1.0 - w_mid_T) * cu_short);
  if (prev && prev->has_c1 && constrained) {
    // Previous-wrap memory: c1 stays on the side of the line it had; if the
    // estimate turned over, c1 is the surface point the other way from m_u.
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
    auto on_side = [&](int sg) {
      const T arc = sg > 0 ? arc_p : arc_m;
      const T mid = th1 + sg * (a1 + 0.5 * arc);
      const V3<T> m(cos(mid), sin(mid), T(0.0));
      return wrap_axis == 2 ? true : dsign(value_of(m[wrap_axis])) == wrap_sign;
    };
    // The path leaves p1 towards the active quadrant: of the two tangent
    // points from p1 (th1 + a1 counter-clockwise, th1 - a1 clockwise), the one
    // on the active side fixes the direction, also when that is the long way
    // round (a path approaching from the far side). Only when both or neither
    // are active does the side of the arc's midpoint decide.
    auto tangent_active = [&](const T& ang) {
      const V3<T> m(cos(ang), sin(ang), T(0.0));
      return wrap_axis == 2 || dsign(value_of(m[wrap_axis])) == wrap_sign;
    };
    const bool r1_ccw = tangent_active(th1 + a1), r1_cw = tangent_active(th1 - a1);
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
  // Newton on g(phi) = d(dist2)/dphi / 2 = e . c' (e is normal to d), in T so
  // that phi carries its exact (implicit-function) derivatives.
  T phi = T(best);
  int extra = 0;
  for (int it = 0; it < 40 && extra < 3; ++it) {
    const V3<T> c(R * cos(phi), R * sin(phi), T(0.0));
    const V3<T> c1(-R * sin(phi), R * cos(phi), T(0.0));
    const V3<T> c2(-R * cos(phi), -R * sin(phi), T(0.0));
    const V3<T> w = c - p1;
    const V3<T> e = w - (dot(w, d) / dd) * d;
    const V3<T> e1 = c1 - (dot(c1, d) / dd) * d;
    const T g = dot(e, c1);
    const T H = dot(e1, c1) + dot(e, c2);
    if (!(value_of(H) > 0.0)) break;
    const T step = g / H;
    phi = phi - step;
    if (std::fabs(value_of(step)) < 1e-13) ++extra;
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
