// McLean 2003 Hill muscle (REFERENCE §1) and the muscle-model interface.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "muscles/hill_curves.h"
#include "muscles/mclean2003_muscle.h"
#include "muscles/muscle_registry.h"

using namespace fesarm;

namespace {
MuscleParameters biceps() { return {"biceps", 1000.0, 0.1422, 0.2298}; }  // Table 2
McLean2003Muscle make_biceps() { return McLean2003Muscle(biceps(), McLean2003Constants{}); }
// Tendon elongation (m) at which the SEE carries force f (Fmax units).
double elongation_for(double f, const McLean2003Muscle& m) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double L = mid + m.parameters().optimal_fibre_length_m + m.parameters().tendon_slack_length_m;
    (m.tendon_force_norm(1.0, L) < f ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST_CASE("F = Fmax at Lce = Lceopt, a = 1, v = 0", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  CHECK(hill::force_length(1.0, 0.56) == 1.0);
  CHECK(hill::force_velocity(0.0, {}) == 1.0);
  // The muscle-tendon length at which the tendon carries exactly Fmax with
  // the fibre at optimal length: the fibre must then be at rest (v = 0).
  const double x = elongation_for(1.0, m);
  const double L = 0.1422 + 0.2298 + x;
  const double state[2] = {1.0, 1.0};
  double xdot[2];
  m.derivatives(state, 1.0, {L, 0.0}, xdot);
  CHECK(xdot[0] == Approx(0.0).margin(1e-12));  // u = a: no activation change
  CHECK(xdot[1] == Approx(0.0).margin(1e-9));
  CHECK(m.force_N(state, {L, 0.0}) == Approx(1000.0).epsilon(1e-9));
  // The SEE reaches Fmax near strain umax (k1 adds a tiny linear part).
  CHECK(x / 0.2298 == Approx(0.04).epsilon(1e-3));
}

TEST_CASE("force-velocity branches and slopes are continuous at v = 0", "[muscle]") {
  const hill::ForceVelocityConstants fv;
  const double h = 1e-7;
  CHECK(hill::force_velocity(-h, fv) == Approx(1.0).margin(1e-5));
  CHECK(hill::force_velocity(+h, fv) == Approx(1.0).margin(1e-5));
  const double slope_short = (hill::force_velocity(-h, fv) - hill::force_velocity(-2 * h, fv)) / h;
  const double slope_long = (hill::force_velocity(2 * h, fv) - hill::force_velocity(h, fv)) / h;
  CHECK(slope_short == Approx(slope_long).epsilon(1e-4));
  CHECK(hill::force_velocity_slope(-1e-12, fv) == Approx(hill::force_velocity_slope(0.0, fv)).epsilon(1e-9));
  // Known limits: zero force at -Vmax, gmax plateau for fast lengthening.
  CHECK(hill::force_velocity(-fv.vmax, fv) == Approx(0.0).margin(1e-12));
  CHECK(hill::force_velocity(1e6, fv) == Approx(fv.gmax).epsilon(1e-4));
}

TEST_CASE("fibre velocity solve round-trips through the implicit balance", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ua(0.0, 1.0), ul(0.4, 1.6), ux(-0.005, 0.012);
  int shortening = 0, lengthening = 0;
  for (int k = 0; k < 2000; ++k) {
    const double a = ua(rng), lce = ul(rng);
    const double L = lce * 0.1422 + 0.2298 + ux(rng);
    const double state[2] = {a, lce};
    double xdot[2];
    m.derivatives(state, 0.3, {L, 0.0}, xdot);
    (xdot[1] < 0 ? shortening : lengthening)++;
    double r[2];
    m.residual(state, xdot, 0.3, {L, 0.0}, r);
    CHECK(r[0] == Approx(0.0).margin(1e-12));
    // balance in Fmax units; the relative size of the terms is O(1)
    CHECK(r[1] == Approx(0.0).margin(1e-9));
  }
  CHECK(shortening > 100);
  CHECK(lengthening > 100);
}

TEST_CASE("zero force below tendon slack length", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  const double state[2] = {1.0, 1.0};
  const double L_slack = 0.1422 + 0.2298;  // fibre at Lceopt, tendon exactly slack
  CHECK(m.force_N(state, {L_slack, 0.0}) == 0.0);
  CHECK(m.force_N(state, {L_slack - 0.01, 0.0}) == 0.0);
  CHECK(m.force_N(state, {L_slack + 0.001, 0.0}) > 0.0);
  CHECK(m.force_length_derivative_N_per_m(state, {L_slack - 0.01, 0.0}) == 0.0);
}

TEST_CASE("dF/dL equals the finite difference of the tendon force", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  const double state[2] = {0.5, 0.9};
  for (double L : {0.36, 0.365, 0.37, 0.38}) {
    const double h = 1e-7;
    const double fd = (m.force_N(state, {L + h, 0.0}) - m.force_N(state, {L - h, 0.0})) / (2 * h);
    if (m.force_N(state, {L - h, 0.0}) > 0)
      CHECK(m.force_length_derivative_N_per_m(state, {L, 0.0}) == Approx(fd).epsilon(1e-6));
  }
}

TEST_CASE("equilibrium states balance tendon and fibre force at rest", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  for (double a : {0.0, 0.01, 0.3, 1.0}) {
    for (double L : {0.33, 0.37, 0.40}) {
      double x[2];
      m.equilibrium_states(a, L, x);
      CHECK(x[0] == a);
      double xdot[2];
      m.derivatives(x, a, {L, 0.0}, xdot);
      CHECK(xdot[1] == Approx(0.0).margin(1e-6));  // fibre at rest
    }
  }
  double x[2];
  m.equilibrium_states(0.0, 0.30, x);  // relaxed rule: tendon exactly slack
  CHECK(x[1] * 0.1422 + 0.2298 == Approx(0.30).epsilon(1e-12));
  CHECK_THROWS_WITH(m.equilibrium_states(0.5, 0.2, x), Catch::Contains("tendon slack"));
}

TEST_CASE("activation follows McLean 2003 eq. 3", "[muscle]") {
  const McLean2003Muscle m = make_biceps();
  const double state[2] = {0.2, 1.0};
  double xdot[2];
  m.derivatives(state, 1.0, {0.4, 0.0}, xdot);
  CHECK(xdot[0] == Approx((1.0 - 0.2) / 0.05));   // full excitation: 1/Tact
  m.derivatives(state, 0.0, {0.4, 0.0}, xdot);
  CHECK(xdot[0] == Approx(-0.2 / 0.06));          // no excitation: 1/Tdeact
  m.derivatives(state, 7.0, {0.4, 0.0}, xdot);    // excitation is clipped to 1
  CHECK(xdot[0] == Approx((1.0 - 0.2) / 0.05));
}

TEST_CASE("registry: unknown names and bad constants are clear errors", "[muscle][registry]") {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  CHECK(reg.contains("mclean2003"));
  CHECK_THROWS_WITH(reg.get("hill_typo"), Catch::Contains("unknown muscle model 'hill_typo'") &&
                                              Catch::Contains("mclean2003"));
  CHECK_THROWS_WITH(reg.make("mclean2003", biceps(), {{"fl_widht", 0.6}}),
                    Catch::Contains("unknown constant 'fl_widht'") && Catch::Contains("fl_width"));
  CHECK_THROWS_WITH(reg.make("mclean2003", biceps(), {{"fl_width", -1.0}}),
                    Catch::Contains("fl_width") && Catch::Contains("outside"));
  CHECK_THROWS_WITH(reg.make("mclean2003", biceps(), {{"fl_width", std::nan("")}}),
                    Catch::Contains("fl_width"));
  CHECK_THROWS_WITH(reg.make("mclean2003", {"bad", -5.0, 0.1, 0.2}, {}),
                    Catch::Contains("'bad'") && Catch::Contains("positive"));
  CHECK_THROWS(reg.add(McLean2003Muscle::type_info()));  // duplicate name
  auto m = reg.make("mclean2003", biceps(), {{"fl_width", 0.63}});
  CHECK(dynamic_cast<const McLean2003Muscle&>(*m).constants().fl_width == 0.63);
}
