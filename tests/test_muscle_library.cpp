// Thelen 2003, De Groote 2016 and Millard 2012 muscles: their published
// curves at tabulated / characteristic points, the static fibre-tendon equilibrium, and the muscle
// power balance over a movement (path work = tendon + passive energy change
// + contractile + damping work).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "muscles/degroote2016_muscle.h"
#include "muscles/millard2012_muscle.h"
#include "muscles/muscle_registry.h"
#include "muscles/thelen2003_muscle.h"
#include "tests/support/example_reach.h"

using namespace fesarm;

namespace {
const MuscleParameters kBiceps{"biceps", 1000.0, 0.1422, 0.2298};  // Jagodnik 2010 Table 2
constexpr double kPi = 3.14159265358979323846;
}  // namespace

TEST_CASE("Thelen 2003 curves at the paper's defining points", "[muscle][thelen2003]") {
  const Thelen2003Constants k;
  // Tendon: toe ends at eps_toe = 0.609 eps0T with F~toe = 0.33; the linear
  // part reaches ~Fmax at eps0T (klin = 1.712/eps0T); slopes match at the toe end.
  const double eps_toe = 0.609 * k.tendon_strain_at_fmax;
  CHECK(thelen2003::tendon_force(0.0, k) == 0.0);
  CHECK(thelen2003::tendon_force(eps_toe, k) == Approx(0.33).epsilon(1e-12));
  CHECK(thelen2003::tendon_force(k.tendon_strain_at_fmax, k) == Approx(1.0).margin(1e-3));
  CHECK(thelen2003::tendon_stiffness(eps_toe * (1 - 1e-12), k) ==
        Approx(thelen2003::tendon_stiffness(eps_toe * (1 + 1e-12), k)).epsilon(2e-3));
  // Active FL (eq. 2): 1 at optimum, 1/e at l~ = 1 +- sqrt(gamma).
  CHECK(thelen2003::active_force_length(1.0, k) == 1.0);
  CHECK(thelen2003::active_force_length(1.0 + std::sqrt(k.kshape_active), k) == Approx(std::exp(-1.0)));
  CHECK(thelen2003::active_force_length(1.0 - std::sqrt(k.kshape_active), k) == Approx(std::exp(-1.0)));
  // Passive (eq. 3): 0 at optimum, Fmax at strain eps0M.
  CHECK(thelen2003::passive_force_length(1.0, k) == 0.0);
  CHECK(thelen2003::passive_force_length(1.0 + k.fibre_strain_at_fmax, k) == Approx(1.0));
  // Force-velocity (eq. 6): isometric at f = a fL; at a = 1, f = 0 the fibre
  // shortens at Vmax; eccentric slope df/dv at isometric is twice the
  // concentric one; force approaches F~len a fL as v -> +inf.
  CHECK(thelen2003::fibre_velocity(0.7, 1.0, 0.7, k) == Approx(0.0).margin(1e-14));
  CHECK(thelen2003::fibre_velocity(0.0, 1.0, 1.0, k) == Approx(-k.vmax_per_s));
  CHECK(thelen2003::fibre_velocity(0.0, 0.5, 1.0, k) == Approx(-(0.25 + 0.75 * 0.5) * k.vmax_per_s));
  const double h = 1e-7;
  const double dvdf_con = (thelen2003::fibre_velocity(1.0, 1.0, 1.0, k) -
                           thelen2003::fibre_velocity(1.0 - h, 1.0, 1.0, k)) / h;
  const double dvdf_ecc = (thelen2003::fibre_velocity(1.0 + h, 1.0, 1.0, k) -
                           thelen2003::fibre_velocity(1.0, 1.0, 1.0, k)) / h;
  CHECK(dvdf_con / dvdf_ecc == Approx(2.0).epsilon(1e-5));
  // eq. 6 eccentric branch at f = 1.2, a = fL = 1: 10 * 0.2 / ((2 + 8) * 0.2 / 0.4) = 0.4.
  CHECK(thelen2003::fibre_velocity(1.2, 1.0, 1.0, k) == Approx(0.4));
  // ... and continued linearly (C1) beyond 0.95 F~len.
  const double f0 = 0.95 * k.flen;
  CHECK((thelen2003::fibre_velocity(f0 + 2 * h, 1.0, 1.0, k) - thelen2003::fibre_velocity(f0 + h, 1.0, 1.0, k)) ==
        Approx(thelen2003::fibre_velocity(f0 - h, 1.0, 1.0, k) - thelen2003::fibre_velocity(f0 - 2 * h, 1.0, 1.0, k))
            .epsilon(1e-4));
  // Activation (eq. 1): tau = tau_act (0.5 + 1.5 a) up, tau_deact/(0.5 + 1.5 a) down.
  CHECK(thelen2003::activation_rate(0.0, 1.0, k) == Approx(1.0 / (0.5 * k.activation_time_s)));
  CHECK(thelen2003::activation_rate(1.0, 0.0, k) == Approx(-2.0 / k.deactivation_time_s));
}

TEST_CASE("De Groote 2016 curves at their published values", "[muscle][degroote2016]") {
  const DeGroote2016Constants k;
  // Tendon: -0.0118 at slack (the published curve), Fmax at strain 0.0474
  // (l~T = c2 + ln((1 + c3)/c1)/kT).
  CHECK(degroote2016::tendon_force(1.0, k) == Approx(0.2 * std::exp(35 * 0.005) - 0.25));
  CHECK(degroote2016::tendon_force(1.0, k) == Approx(-0.0118).margin(1e-4));
  CHECK(degroote2016::tendon_force(1.0474, k) == Approx(1.0).margin(3e-3));
  // Active FL: ~1 at optimum, its maximum near l~M = 1 (the three-Gaussian
  // fit), small at 0.5 and 1.6.
  CHECK(degroote2016::active_force_length(1.0) == Approx(1.0).margin(2e-3));
  double best_l = 0, best_f = 0;
  for (double l = 0.5; l < 1.6; l += 1e-4)
    if (degroote2016::active_force_length(l) > best_f) best_f = degroote2016::active_force_length(l), best_l = l;
  CHECK(best_l == Approx(1.0).margin(0.02));
  CHECK(best_f == Approx(1.0).margin(5e-3));
  CHECK(degroote2016::active_force_length(0.5) < 0.2);
  CHECK(degroote2016::active_force_length(1.6) < 0.2);
  // Passive: 0 at optimum, Fmax at strain e0 = 0.6.
  CHECK(degroote2016::passive_force_length(1.0, k) == 0.0);
  CHECK(degroote2016::passive_force_length(1.6, k) == Approx(1.0));
  // Force-velocity: ~1 isometric, ~0 at maximum shortening, eccentric
  // plateau ~1.8 at v~ = 1.
  CHECK(degroote2016::force_velocity(0.0) == Approx(1.0).margin(3e-3));
  CHECK(degroote2016::force_velocity(-1.0) == Approx(0.0).margin(0.015));
  CHECK(degroote2016::force_velocity(1.0) == Approx(1.79).margin(0.01));
  // The velocity solve inverts the fibre force for any a fL, including 0.
  for (double afl : {0.0, 0.3, 1.0})
    for (double ft : {-0.01, 0.2, 0.9, 1.5}) {
      const double v = degroote2016::fibre_velocity(ft, afl, 0.05, k.fibre_damping);
      CHECK(afl * degroote2016::force_velocity(v) + 0.05 + k.fibre_damping * v == Approx(ft).margin(1e-12));
    }
  // Smooth activation: rises faster than it falls (tau_a < tau_d).
  CHECK(degroote2016::activation_rate(0.0, 1.0, k) > -degroote2016::activation_rate(1.0, 0.0, k));
}

TEST_CASE("Thelen, De Groote and Millard fibres are at rest at their static equilibrium",
          "[muscle][equilibrium]") {
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  for (const std::string type : {"thelen2003", "degroote2016", "millard2012"}) {
    auto m = registry.make(type, kBiceps, {});
    for (double a : {0.0, 0.05, 0.5, 1.0})
      for (double L : {0.33, 0.37, 0.41}) {
        INFO(type << " a = " << a << " L = " << L);
        double x[2], xdot[2];
        m->equilibrium_states(a, L, x);
        m->derivatives(x, a, {L, 0.0}, xdot);
        CHECK(x[0] == a);
        CHECK(std::fabs(xdot[1]) < 1e-8);  // lMopt/s
        if (a >= 0.5) CHECK(m->force_N(x, {L, 0.0}) > 100.0);
      }
    double x[2];
    CHECK_THROWS_AS(m->equilibrium_states(0.5, 0.2, x), std::domain_error);  // shorter than Lslack
  }
}

namespace {
// Power balance over a movement: integrate the muscle's states with RK4 on
// a prescribed path Lm(t) and excitation u(t), together with the path work
// int F_T Lm' dt and the contractile / damping work; returns
// (path work, energy-change + CE + damping work), J.
struct PowerTerms {
  double path_J, stored_and_dissipated_J;
};
using ForceSplit = std::function<void(const double* x, double lce_dot, double L, double* ce_N,
                                      double* damping_N)>;
using Energy = std::function<double(const double* x, double L)>;

PowerTerms power_balance(const MuscleModel& m, const ForceSplit& split, const Energy& stored_J) {
  const double L0 = 0.37, A = 0.02, w = 2 * kPi;
  auto path = [&](double t) { return MusclePathState{L0 + A * std::sin(w * t), A * w * std::cos(w * t)}; };
  auto u = [&](double t) { return 0.5 + 0.45 * std::sin(3 * kPi * t); };
  const double lopt = m.parameters().optimal_fibre_length_m;
  // y = (a, lce, W_path, W_ce, W_damp)
  auto f = [&](double t, const double* y, double* dy) {
    const MusclePathState p = path(t);
    m.derivatives(y, u(t), p, dy);
    double ce = 0, damp = 0;
    split(y, dy[1], p.length_m, &ce, &damp);
    const double v_mps = dy[1] * lopt;
    dy[2] = m.force_N(y, p) * p.lengthening_speed_mps;
    dy[3] = ce * v_mps;
    dy[4] = damp * v_mps;
  };
  double y[5] = {0, 0, 0, 0, 0};
  m.equilibrium_states(u(0.0), path(0.0).length_m, y);
  const double E0 = stored_J(y, path(0.0).length_m);
  const double dt = 2e-5;
  const int n = 50000;  // 1 s
  double k1[5], k2[5], k3[5], k4[5], tmp[5];
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    f(t, y, k1);
    for (int j = 0; j < 5; ++j) tmp[j] = y[j] + 0.5 * dt * k1[j];
    f(t + 0.5 * dt, tmp, k2);
    for (int j = 0; j < 5; ++j) tmp[j] = y[j] + 0.5 * dt * k2[j];
    f(t + 0.5 * dt, tmp, k3);
    for (int j = 0; j < 5; ++j) tmp[j] = y[j] + dt * k3[j];
    f(t + dt, tmp, k4);
    for (int j = 0; j < 5; ++j) y[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  const double E1 = stored_J(y, path(n * dt).length_m);
  return {y[2], (E1 - E0) + y[3] + y[4]};
}
}  // namespace

TEST_CASE("De Groote 2016 power balance: path work = tendon + passive + CE + damping work",
          "[muscle][degroote2016][power]") {
  const DeGroote2016Constants k;
  const DeGroote2016Muscle m(kBiceps, k);
  const double F = kBiceps.max_isometric_force_N, lopt = kBiceps.optimal_fibre_length_m,
               ls = kBiceps.tendon_slack_length_m;
  auto split = [&](const double* x, double lce_dot, double, double* ce, double* damp) {
    const double v = lce_dot / k.vmax_per_s;
    *ce = F * x[0] * degroote2016::active_force_length(x[1]) * degroote2016::force_velocity(v);
    *damp = F * k.fibre_damping * v;
  };
  auto stored = [&](const double* x, double L) {
    return F * ls * degroote2016::tendon_energy(m.tendon_length_norm(x[1], L), k) +
           F * lopt * degroote2016::passive_energy(x[1], k);
  };
  const PowerTerms p = power_balance(m, split, stored);
  INFO("path work " << p.path_J << " J, stored + dissipated " << p.stored_and_dissipated_J << " J");
  CHECK(std::fabs(p.path_J) > 1.0);  // a real movement: the path does work of order joules
  CHECK(p.stored_and_dissipated_J == Approx(p.path_J).epsilon(1e-6));
}

TEST_CASE("Thelen 2003 power balance: path work = tendon + passive + CE work",
          "[muscle][thelen2003][power]") {
  const Thelen2003Constants k;
  const Thelen2003Muscle m(kBiceps, k);
  const double F = kBiceps.max_isometric_force_N, lopt = kBiceps.optimal_fibre_length_m,
               ls = kBiceps.tendon_slack_length_m;
  // The CE force is the one whose eq.-6 velocity is the fibre's velocity:
  // invert eq. 6 by bisection (it is increasing in the force).
  auto split = [&](const double* x, double lce_dot, double, double* ce, double* damp) {
    const double fl = thelen2003::active_force_length(x[1], k);
    double lo = -5.0, hi = 5.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (thelen2003::fibre_velocity(mid, x[0], fl, k) < lce_dot ? lo : hi) = mid;
    }
    *ce = F * 0.5 * (lo + hi);
    *damp = 0.0;  // Thelen 2003 has no damping element
  };
  auto stored = [&](const double* x, double L) {
    return F * ls * thelen2003::tendon_energy(m.tendon_strain(x[1], L), k) +
           F * lopt * thelen2003::passive_energy(x[1], k);
  };
  const PowerTerms p = power_balance(m, split, stored);
  INFO("path work " << p.path_J << " J, stored + dissipated " << p.stored_and_dissipated_J << " J");
  CHECK(std::fabs(p.path_J) > 1.0);
  CHECK(p.stored_and_dissipated_J == Approx(p.path_J).epsilon(1e-6));
}

namespace {
// Second derivative by central differences of the curve's own slope.
double curvature(const QuinticBezierCurve& c, double x, double h = 1e-6) {
  return (c.slope(x + h) - c.slope(x - h)) / (2 * h);
}
}  // namespace

TEST_CASE("Quintic Bezier curve: through its points with their slopes, C2, exact integral",
          "[muscle][millard2012][bezier]") {
  const std::vector<CurvePoint> pts = {{0.0, 0.0, 0.0}, {1.0, 0.5, 1.0}, {2.0, 2.0, 2.0}};
  const QuinticBezierCurve c("test", pts, {0.3, 0.8});
  for (const CurvePoint& p : pts) {
    CHECK(c.value(p.x) == Approx(p.y).margin(1e-12));
    CHECK(c.slope(p.x) == Approx(p.dydx).margin(1e-9));
  }
  // C2 at the inner knot: the second derivative is ~0 on both sides.
  CHECK(std::fabs(curvature(c, 1.0 - 1e-4)) < 1e-2);
  CHECK(std::fabs(curvature(c, 1.0 + 1e-4)) < 1e-2);
  CHECK(std::fabs(curvature(c, 0.5)) > 0.1);  // ... but it does bend between the knots
  // slope() is the derivative of value(); integral() that of y.
  for (double x : {0.13, 0.77, 1.41, 1.93}) {
    const double h = 1e-6;
    CHECK((c.value(x + h) - c.value(x - h)) / (2 * h) == Approx(c.slope(x)).epsilon(1e-6));
    double trap = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) trap += 0.5 * (c.value(x * i / n) + c.value(x * (i + 1) / n)) * x / n;
    CHECK(c.integral(x) == Approx(trap).epsilon(1e-7));
  }
  // solve_affine: the x with cy y(x) + cx x = r, inside and beyond the segments, also for cy = 0.
  for (double cy : {0.0, 0.3, 2.0})
    for (double r : {-1.0, 0.2, 1.1, 2.5, 6.0}) {
      const double x = c.solve_affine(cy, 0.1, r);
      CHECK(cy * c.value(x) + 0.1 * x == Approx(r).margin(1e-12));
    }
  // Linear beyond the ends.
  CHECK(c.value(3.0) == Approx(4.0));
  CHECK(c.integral(3.0) - c.integral(2.0) == Approx(3.0));
  // A corner whose tangent lines meet outside the segment is refused.
  CHECK_THROWS_AS(QuinticBezierCurve("bad", {{0.0, 0.0, 0.0}, {1.0, 1.0, 0.5}}, {0.5}), std::invalid_argument);
  CHECK_THROWS_AS(QuinticBezierCurve("bad", {{0.0, 0.0, 1.0}, {1.0, 0.5, 1.0}}, {0.5}), std::invalid_argument);
}

TEST_CASE("Millard 2012 curves at their characteristic points", "[muscle][millard2012]") {
  const Millard2012Constants k;
  const Millard2012Curves c = make_millard2012_curves(k);
  const double h = 1e-6;
  // Tendon: 0 with slope 0 at slack; f_toe = 2/3 at the toe end with the
  // linear stiffness k_iso = 1.375/0.049; 1 at strain 0.049; C2 at the toe end.
  CHECK(c.tendon.value(1.0) == 0.0);
  CHECK(c.tendon.value(0.98) == 0.0);  // no compression below slack
  CHECK(c.tendon.slope(1.0 + h) == Approx(0.0).margin(1e-3));
  const double x_toe = 1.049 - (1.0 / 3.0) * 0.049 / 1.375;
  CHECK(c.tendon.x_last() == Approx(x_toe));
  CHECK(c.tendon.value(x_toe) == Approx(2.0 / 3.0));
  CHECK(c.tendon.slope(x_toe - h) == Approx(1.375 / 0.049).epsilon(1e-4));
  CHECK(c.tendon.value(1.049) == Approx(1.0).epsilon(1e-12));
  CHECK(c.tendon.slope(1.049) == Approx(1.375 / 0.049));
  CHECK(std::fabs(curvature(c.tendon, x_toe - 1e-4)) < 1e-2 * 1.375 / 0.049 / 0.049);
  // Passive fibre: 0 at optimum, slope k_low at the low-force point, 1 with
  // slope 2/0.7 at strain 0.7.
  CHECK(c.passive.value(1.0) == 0.0);
  CHECK(c.passive.value(0.8) == 0.0);
  CHECK(c.passive.slope(1.07) == Approx(0.2));
  CHECK(c.passive.value(1.7) == Approx(1.0));
  CHECK(c.passive.slope(1.7 - h) == Approx(2.0 / 0.7).epsilon(1e-4));
  // Active FL: 1 with slope 0 at the optimum, which is its maximum; the
  // minimum 0.1 at 0.4441 and 1.8123 (and flat beyond); the shallow
  // ascending limb's slope 0.8616 between the transition 0.73 and the plateau.
  CHECK(c.active.value(1.0) == Approx(1.0));
  CHECK(c.active.slope(1.0) == Approx(0.0).margin(1e-9));
  CHECK(c.active.value(0.4441) == Approx(0.1));
  CHECK(c.active.value(1.8123) == Approx(0.1));
  CHECK(c.active.value(0.3) == Approx(0.1));
  CHECK(c.active.value(2.0) == Approx(0.1));
  CHECK(c.active.slope(0.5 * (0.73 + 0.95)) == Approx(0.8616));
  double prev = c.active.value(0.4441);
  bool rising = true, falling = true;
  for (double l = 0.45; l <= 1.0; l += 0.005) rising = rising && c.active.value(l) >= prev, prev = c.active.value(l);
  for (double l = 1.005; l <= 1.8123; l += 0.005) falling = falling && c.active.value(l) <= prev, prev = c.active.value(l);
  CHECK(rising);
  CHECK(falling);
  // Force-velocity: 0 at maximum shortening (slope 0), near-vmax slopes
  // 0.25 and 0.15, 1 with slope 5 isometric, 1.4 at maximum lengthening.
  CHECK(c.force_velocity.value(-1.0) == Approx(0.0).margin(1e-15));
  CHECK(c.force_velocity.slope(-1.0 + h) == Approx(0.0).margin(1e-3));
  CHECK(c.force_velocity.slope(-0.9) == Approx(0.25));
  CHECK(c.force_velocity.value(0.0) == Approx(1.0));
  CHECK(c.force_velocity.slope(0.0) == Approx(5.0));
  CHECK(c.force_velocity.slope(0.9) == Approx(0.15));
  CHECK(c.force_velocity.value(1.0) == Approx(1.4));
  CHECK(c.force_velocity.value(1.5) == Approx(1.4));  // flat beyond vmax (slope 0)
  for (double v = -0.99; v < 1.0; v += 0.01) CHECK(c.force_velocity.slope(v) >= 0.0);
}

TEST_CASE("Millard 2012 power balance: path work = tendon + passive + CE + damping work",
          "[muscle][millard2012][power]") {
  const Millard2012Constants k;
  const Millard2012Muscle m(kBiceps, k);
  const Millard2012Curves& c = m.curves();
  const double F = kBiceps.max_isometric_force_N, lopt = kBiceps.optimal_fibre_length_m,
               ls = kBiceps.tendon_slack_length_m;
  auto split = [&](const double* x, double lce_dot, double, double* ce, double* damp) {
    const double v = lce_dot / k.vmax_per_s;
    *ce = F * x[0] * c.active.value(x[1]) * c.force_velocity.value(v);
    *damp = F * k.fibre_damping * v;
  };
  auto stored = [&](const double* x, double L) {
    return F * ls * c.tendon.integral(m.tendon_length_norm(x[1], L)) + F * lopt * c.passive.integral(x[1]);
  };
  const PowerTerms p = power_balance(m, split, stored);
  INFO("path work " << p.path_J << " J, stored + dissipated " << p.stored_and_dissipated_J << " J");
  CHECK(std::fabs(p.path_J) > 1.0);
  CHECK(p.stored_and_dissipated_J == Approx(p.path_J).epsilon(1e-6));
}

TEST_CASE("Millard 2012 velocity solve is non-singular at a = 0 and agrees with the residual",
          "[muscle][millard2012]") {
  const Millard2012Muscle m(kBiceps, Millard2012Constants{});
  for (double a : {0.0, 0.3, 1.0})
    for (double lce : {0.6, 1.0, 1.3})
      for (double L : {0.36, 0.38, 0.40}) {
        INFO("a " << a << " lce " << lce << " L " << L);
        const double x[2] = {a, lce};
        double xdot[2], r[2];
        m.derivatives(x, a, {L, 0.0}, xdot);
        REQUIRE(std::isfinite(xdot[1]));
        m.residual(x, xdot, a, {L, 0.0}, r);
        CHECK(r[0] == Approx(0.0).margin(1e-12));
        CHECK(r[1] == Approx(0.0).margin(1e-12));
      }
}

TEST_CASE("Thelen, De Groote and Millard muscles drive the Jagodnik arm to a target", "[muscle][arm]") {
  for (const std::string type : {"mclean2003", "thelen2003", "degroote2016", "millard2012"}) {
    INFO(type);
    std::array<double, 2> e{};
    REQUIRE_NOTHROW(e = testing::example_reach_final_error_deg(type));
    INFO("final errors " << e[0] << ", " << e[1] << " deg");
    // 60 deg to go at the start; every model gets within a few degrees.
    CHECK(e[0] < 6.0);
    CHECK(e[1] < 6.0);
  }
}

TEST_CASE("De Groote 2016 implicit residual under IDA agrees with CVODE's velocity solve",
          "[muscle][degroote2016][ida]") {
  std::array<double, 2> cvode{}, ida{};
  REQUIRE_NOTHROW(cvode = testing::example_reach_final_error_deg("degroote2016", "cvode"));
  REQUIRE_NOTHROW(ida = testing::example_reach_final_error_deg("degroote2016", "ida"));
  CHECK(ida[0] == Approx(cvode[0]).margin(1e-2));
  CHECK(ida[1] == Approx(cvode[1]).margin(1e-2));
}

TEST_CASE("Millard 2012 implicit residual under IDA agrees with CVODE's velocity solve",
          "[muscle][millard2012][ida]") {
  std::array<double, 2> cvode{}, ida{};
  REQUIRE_NOTHROW(cvode = testing::example_reach_final_error_deg("millard2012", "cvode"));
  REQUIRE_NOTHROW(ida = testing::example_reach_final_error_deg("millard2012", "ida"));
  INFO("final errors CVODE " << cvode[0] << ", " << cvode[1] << " deg; IDA " << ida[0] << ", " << ida[1]);
  CHECK(ida[0] == Approx(cvode[0]).margin(1e-2));
  CHECK(ida[1] == Approx(cvode[1]).margin(1e-2));
}

TEST_CASE("activation_output is outputs().activation, bit for bit, for every built-in muscle type",
          "[muscle][outputs]") {
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  for (const std::string& type : registry.names()) {
    auto m = registry.make(type, kBiceps, {});
    std::vector<double> x(static_cast<std::size_t>(m->num_states()));
    for (double a : {0.0, 0.3, 1.0})
      for (double L : {0.35, 0.40}) {
        INFO(type << " a = " << a << " L = " << L);
        m->equilibrium_states(a, L, x.data());
        if (!x.empty()) x[0] = 0.5 * x[0] + 0.1;  // off equilibrium
        const MusclePathState path{L, 0.02};
        CHECK(m->activation_output(x.data(), path) == m->outputs(x.data(), path).activation);
      }
  }
}
