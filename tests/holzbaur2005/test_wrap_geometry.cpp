// Unit tests of the wrapping geometry, per surface type.
#include <catch2/catch.hpp>

#include <cmath>

#include "arm_models/holzbaur2005/wrap_geometry.h"

using namespace fesarm::holz;  // test file only: no SimTK here

TEST_CASE("wrap_sphere_symmetric_analytic", "[holzbaur2005][wrap]") {
  // Points at (+-d, -h... ): p1 = (-d, 0.5r, 0), p2 = (d, 0.5r, 0) around a sphere of radius r:
  // the segment cuts the sphere; tangent length sqrt(d^2 + (r/2)^2 - r^2) each side.
  const double r = 0.03;
  const V3<double> p1(-0.08, 0.5 * r, 0.0), p2(0.08, 0.5 * r, 0.0);
  const auto h = wrap_ellipsoid(p1, p2, V3<double>(r, r, r), -1, 0, true);
  REQUIRE(h.code == WrapCode::Wrapped);
  const double n1 = norm(p1);
  const double tangent = std::sqrt(n1 * n1 - r * r);
  CHECK(norm(h.r1 - p1) == Approx(tangent).margin(1e-12));
  CHECK(norm(h.r2 - p2) == Approx(tangent).margin(1e-12));
  CHECK(norm(h.r1) == Approx(r).margin(1e-12));
  // Tangency: (r1 - p1) . r1 = 0.
  CHECK(std::fabs(dot(h.r1 - p1, h.r1)) < 1e-12);
  CHECK(std::fabs(dot(h.r2 - p2, h.r2)) < 1e-12);
  // Arc = r * (angle between r1 and r2) and passes on the +y side.
  const double ang = std::acos(dot(h.r1, h.r2) / (r * r));
  CHECK(h.arc_m == Approx(r * ang).epsilon(1e-12));
  CHECK(h.r1[1] + h.r2[1] > 0.0);
  // A segment that misses the sphere does not wrap.
  const auto miss = wrap_ellipsoid(V3<double>(-0.08, 2 * r, 0.0), V3<double>(0.08, 2 * r, 0.0), V3<double>(r, r, r), -1, 0, true);
  CHECK(miss.code == WrapCode::NoWrap);
  // A point inside: insideRadius.
  CHECK(wrap_ellipsoid(V3<double>(0.0, 0.5 * r, 0.0), p2, V3<double>(r, r, r), -1, 0, true).code == WrapCode::InsideRadius);
}

TEST_CASE("wrap_sphere_quadrant_forces_side", "[holzbaur2005][wrap]") {
  const double r = 0.03;
  const V3<double> p1(-0.08, 0.2 * r, 0.0), p2(0.08, 0.2 * r, 0.0);
  const auto free_side = wrap_ellipsoid(p1, p2, V3<double>(r, r, r), -1, 0, true);
  const auto forced = wrap_ellipsoid(p1, p2, V3<double>(r, r, r), 1, -1, true);  // quadrant -y
  REQUIRE(free_side.code == WrapCode::Wrapped);
  REQUIRE(forced.code == WrapCode::Wrapped);
  CHECK(free_side.r1[1] > 0.0);
  CHECK(forced.r1[1] < 0.0);
  CHECK(forced.arc_m > free_side.arc_m);
}

TEST_CASE("wrap_ellipsoid_reduces_to_sphere_and_is_tangent", "[holzbaur2005][wrap]") {
  const V3<double> p1(-0.07, 0.01, 0.004), p2(0.06, 0.012, -0.003);
  const auto s = wrap_ellipsoid(p1, p2, V3<double>(0.02, 0.02, 0.02), -1, 0, false);
  const auto e = wrap_ellipsoid(p1, p2, V3<double>(0.02, 0.02 * (1 + 1e-9), 0.02), -1, 0, false);
  REQUIRE(s.code == WrapCode::Mandatory);  // OpenSim: an ellipsoid that is cut is a mandatory wrap
  CHECK(e.arc_m == Approx(s.arc_m).epsilon(1e-7));
  // Genuine ellipsoid: tangent points on the surface, tangent segments
  // (the surface normal at r1 is orthogonal to r1 - p1).
  const V3<double> ax(0.03, 0.02, 0.025);
  const auto h = wrap_ellipsoid(p1, p2, ax, -1, 0, false);
  REQUIRE(h.code == WrapCode::Mandatory);
  auto on_surface = [&](const V3<double>& x) { return x[0] * x[0] / (ax[0] * ax[0]) + x[1] * x[1] / (ax[1] * ax[1]) + x[2] * x[2] / (ax[2] * ax[2]); };
  CHECK(on_surface(h.r1) == Approx(1.0).epsilon(1e-12));
  CHECK(on_surface(h.r2) == Approx(1.0).epsilon(1e-12));
  const V3<double> n1(h.r1[0] / (ax[0] * ax[0]), h.r1[1] / (ax[1] * ax[1]), h.r1[2] / (ax[2] * ax[2]));
  CHECK(std::fabs(dot(normalized(n1), normalized(h.r1 - p1))) < 1e-10);
  // Arc longer than the chord, shorter than the circumscribed detour.
  CHECK(h.arc_m > norm(h.r2 - h.r1));
  CHECK(h.arc_m < 0.5 * M_PI * (ax[0] + ax[1]));
}

TEST_CASE("wrap_cylinder_helix_analytic", "[holzbaur2005][wrap]") {
  // Points on either side of a cylinder (axis z), rising dz: the wrapped path
  // unrolls to a straight line of length sqrt(H^2 + dz^2).
  const double r = 0.01, d = 0.05, dz = 0.02;
  const V3<double> p1(-d, 0.5 * r, 0.0), p2(d, 0.5 * r, dz);
  const auto h = wrap_cylinder(p1, p2, r, 0.2, -1, 0);
  REQUIRE(h.code == WrapCode::Mandatory);
  const double rho = std::sqrt(d * d + 0.25 * r * r);
  const double s = std::sqrt(rho * rho - r * r);
  const double th = std::atan2(0.5 * r, d);
  const double arc = r * (M_PI - 2 * th - 2 * std::acos(r / rho));
  const double H = 2 * s + arc;
  const double total = norm(h.r1 - p1) + h.arc_m + norm(p2 - h.r2);
  CHECK(total == Approx(std::sqrt(H * H + dz * dz)).epsilon(1e-12));
  // Tangent points on the surface, tangency in the cross-section.
  CHECK(std::hypot(h.r1[0], h.r1[1]) == Approx(r).epsilon(1e-12));
  CHECK(std::fabs((h.r1[0] - p1[0]) * h.r1[0] + (h.r1[1] - p1[1]) * h.r1[1]) < 1e-14);
  // Both tangent points beyond the cylinder's end: no wrap.
  CHECK(wrap_cylinder(V3<double>(-d, 0.5 * r, 0.5), V3<double>(d, 0.5 * r, 0.52), r, 0.2, -1, 0).code == WrapCode::NoWrap);
  // Missing the cylinder: no wrap; quadrant +y forces the far side.
  const V3<double> q1(-d, -2 * r, 0.0), q2(d, -2 * r, 0.0);
  CHECK(wrap_cylinder(q1, q2, r, 0.2, -1, 0).code == WrapCode::NoWrap);
  const auto forced = wrap_cylinder(q1, q2, r, 0.2, 1, +1);
  REQUIRE(forced.code == WrapCode::Wrapped);
  CHECK(forced.r1[1] > 0.0);
}

TEST_CASE("wrap_torus_through_hole", "[holzbaur2005][wrap]") {
  // A line through the hole, off-centre by 0.8 x (hole radius): it touches the
  // inner side of the tube and is pushed towards the axis.
  const double R = 0.019, rt = 0.008;  // INFSP's torus: hole radius R - rt = 0.011
  const V3<double> p1(0.013, 0.0, -0.05), p2(0.013, 0.001, 0.05);
  const auto h = wrap_torus(p1, p2, R, rt, -1, 0);
  REQUIRE((h.code == WrapCode::Mandatory || h.code == WrapCode::Wrapped));
  // Tangent points on the tube surface, on the hole side (|xy| < R).
  auto tube_dist = [&](const V3<double>& x) { const double rho = std::hypot(x[0], x[1]); return std::hypot(rho - R, x[2]); };
  // (on the tangent cylinder that replaces the tube near c: on the tube to < 1 um)
  CHECK(tube_dist(h.r1) == Approx(rt).margin(1e-6));
  CHECK(tube_dist(h.r2) == Approx(rt).margin(1e-6));
  CHECK(std::hypot(h.r1[0], h.r1[1]) < R);
  // The wrapped path is longer than the straight line, and a line far inside
  // the hole (on the axis) does not touch the tube.
  CHECK(norm(h.r1 - p1) + h.arc_m + norm(p2 - h.r2) > norm(p2 - p1));
  const auto none = wrap_torus(V3<double>(0.0, 0.0, -0.05), V3<double>(0.0, 0.0, 0.05), R, rt, -1, 0);
  CHECK(none.code == WrapCode::NoWrap);
}

TEST_CASE("wrap_lengths_differentiate_exactly", "[holzbaur2005][wrap]") {
  using D = fesarm::Dual<double, 1>;
  auto L = [](const auto& x, int type) {
    using T = std::decay_t<decltype(x)>;
    const V3<T> p1(T(-0.06), x, T(0.001)), p2(T(0.05), T(0.004), T(0.01));
    WrapHit<T> h;
    if (type == 0) h = wrap_ellipsoid(p1, p2, V3<double>(0.03, 0.02, 0.025), -1, 0, false);
    if (type == 1) h = wrap_cylinder(p1, p2, 0.01, 0.2, -1, 0);
    if (type == 2) h = wrap_torus(V3<T>(T(0.013), T(0.0), T(-0.05)), V3<T>(x + 0.013, T(0.001), T(0.05)), 0.019, 0.008, -1, 0);
    if (type == 2) return norm(h.r1 - V3<T>(T(0.013), T(0.0), T(-0.05))) + h.arc_m + norm(V3<T>(x + 0.013, T(0.001), T(0.05)) - h.r2);
    return norm(h.r1 - p1) + h.arc_m + norm(p2 - h.r2);
  };
  for (int type = 0; type < 3; ++type) {
    const double x0 = type == 2 ? 0.0005 : 0.003, hstep = 1e-6;
    const D xd = D::variable(x0, 0);
    const double dLdx = L(xd, type).d[0];
    const double fd = (L(x0 + hstep, type) - L(x0 - hstep, type)) / (2 * hstep);
    INFO("surface type " << type);
    CHECK(dLdx == Approx(fd).margin(1e-6));
  }
}
