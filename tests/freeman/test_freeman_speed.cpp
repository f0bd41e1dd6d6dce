// The Freeman trial's fast path (issue 26): the arm stepped in its
// coordinates [ϑu, ϑf] (engine/coordinate_arm_system.h) by ARKODE's explicit
// Dormand-Prince 5(4) with every step ending on the sample grid, against the
// former path (CVODE BDF on the 3 mobilities, projected onto the forearm
// constraint); the refusals of the combinations that cannot work.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/arm_system.h"
#include "engine/coordinate_arm_system.h"
#include "engine/simulate.h"
#include "studies/freeman_ilc/engine_trial.h"

using namespace fesarm;

namespace {
FreemanStudy default_study(const std::vector<std::string>& overrides = {}) {
  return read_freeman_study(
      Config::from_file(std::string(FESARM_SOURCE_DIR) + "/configs/freeman_ilc.toml", overrides));
}
}  // namespace

TEST_CASE("Freeman trial: ERK on the coordinates equals CVODE on the projected mobilities", "[freeman][engine][speed]") {
  const FreemanStudy fast = default_study();
  REQUIRE(fast.integrator.method == "erk");
  REQUIRE(fast.step_coordinates);
  const FreemanStudy before = default_study({"integrator.method=cvode", "integrator.state=mobilities"});
  REQUIRE_FALSE(before.step_coordinates);
  const FreemanContext ctx_fast(fast), ctx_before(before);
  const Eigen::VectorXd v = ctx_fast.reference.q.col(1).head(ctx_fast.reference.N);  // trial 1
  const TrialResult a = run_trial(ctx_fast, v, 0);
  const TrialResult b = run_trial(ctx_before, v, 0);
  const double dthu = (a.thu - b.thu).cwiseAbs().maxCoeff(), dthf = (a.thf - b.thf).cwiseAbs().maxCoeff();
  INFO("max |dthu| " << dthu << " rad, |dthf| " << dthf << " rad; RMS hand error " << a.rms_hand_error_mm
                     << " vs " << b.rms_hand_error_mm << " mm; steps " << a.integrator_steps << " vs "
                     << b.integrator_steps);
  // Both are within 2e-7 rad of an rtol-1e-10 run (bench_freeman_trial); an
  // ERK step reusing the last stage across a sample (the slope of v jumps
  // there) misses this by 20x.
  CHECK(dthu < 1e-6);
  CHECK(dthf < 1e-6);
  CHECK(std::abs(a.rms_hand_error_mm - b.rms_hand_error_mm) < 1e-5);
  CHECK(std::abs(a.thf[a.thf.size() - 1] - a.thf[0]) > 0.3);  // a real movement
}

TEST_CASE("Coordinate state of the Freeman arm: a round trip through the mobilities, and c'' of the reduced solve",
          "[freeman][engine][speed]") {
  const FreemanStudy s = default_study();
  const FreemanContext ctx(s);
  const LinearisingPD fes = make_trial_feedback(ctx, ctx.reference.q.col(1).head(ctx.reference.N));
  ArmSystem arm(*ctx.model, fes);
  CoordinateArmSystem cs(arm);
  REQUIRE(cs.size() == 2 * 2 + 2);  // [ϑu, ϑf, rates, triceps g, ġ]
  InitialCondition ic;
  ic.q_rad = Eigen::Vector2d(0.3, 1.1);
  ic.u_radps = Eigen::Vector2d(0.4, -0.7);
  ic.initial_activation = 0.2;
  const std::vector<double> y_arm = initial_state(arm, ic, fes);
  std::vector<double> yc(6), back(y_arm.size()), f(6), f_arm(y_arm.size());
  cs.from_mobilities(0.0, y_arm.data(), yc.data());
  CHECK(yc[0] == Approx(0.3).margin(1e-12));
  CHECK(yc[1] == Approx(1.1).margin(1e-12));
  CHECK(yc[3] == Approx(-0.7).margin(1e-12));
  cs.to_mobilities(yc.data(), back.data());
  for (std::size_t i = 0; i < y_arm.size(); ++i) CHECK(back[i] == Approx(y_arm[i]).margin(1e-12));
  REQUIRE(cs.rhs(5.3, yc.data(), f.data()) == 0);
  arm.rhs(5.3, y_arm.data(), f_arm.data());
  // ϑ̈f from the mobilities' u̇ through ċ = J u: the same c̈ (J N = I)
  const CoordinateValues& cv = arm.data().coordinates;
  double thf_ddot = cv.Jdot_u[1];
  for (int j = 0; j < 3; ++j) thf_ddot += cv.J(1, j) * f_arm[static_cast<std::size_t>(3 + j)];
  CHECK(f[3] == Approx(thf_ddot).epsilon(1e-9));
  CHECK(f[2] == Approx(f_arm[3]).epsilon(1e-9));  // ϑ̈u = u̇ of the shoulder pin
  CHECK(f[4] == Approx(f_arm[6]).epsilon(1e-12));  // the triceps' states
  CHECK(f[5] == Approx(f_arm[7]).epsilon(1e-12));
}

TEST_CASE("ERK refuses a projected system and the Freeman config says which key", "[freeman][engine][speed]") {
  const FreemanStudy s = default_study();
  const FreemanContext ctx(s);
  const LinearisingPD fes = make_trial_feedback(ctx, ctx.reference.q.col(1).head(ctx.reference.N));
  ArmSystem arm(*ctx.model, fes);
  IntegratorSettings erk;
  erk.method = "erk";
  CHECK_THROWS_WITH(make_integrator(erk, arm), Catch::Contains("constraints"));
  CHECK_THROWS_WITH(default_study({"integrator.state=mobilities"}), Catch::Contains("integrator.state"));
}

TEST_CASE("The ILC input on a given output interval: its own segment up to the interval's end", "[freeman][speed]") {
  const FreemanStudy s = default_study();
  const FreemanContext ctx(s);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(ctx.reference.N);
  v[11] = 1.0;  // a hat: slope +1/Ts on [t_10, t_11], -1/Ts on [t_11, t_12]
  const LinearisingPD fes = make_trial_feedback(ctx, v);
  const double Ts = ctx.reference.Ts_s, t11 = 11 * Ts;
  CHECK(fes.vdot_radps(t11, 10) == Approx(1.0 / Ts));   // the end of interval 10: its slope
  CHECK(fes.vdot_radps(t11) == Approx(-1.0 / Ts));      // from the time alone: the next segment
  CHECK(fes.v_rad(t11, 10) == Approx(1.0));
  CHECK(fes.vdot_radps(t11, 3) == Approx(-1.0 / Ts));   // an interval t is not on: ignored
  CHECK(fes.vdot_radps(10.5 * Ts, 10) == Approx(1.0 / Ts));
}
