// The Holzbaur 2005 arm through the engine (issue 24): passive energy
// balance under gravity through simulate() (CVODE), Simbody's generalized
// gravity through the engine's forward dynamics = -dV/dq of the statics API,
// and the engine's muscle moment arms = the statics API's, over many postures.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "engine/forward_dynamics.h"
#include "engine/simulate.h"
#include "holzbaur_test_support.h"
#include "muscles/muscle_registry.h"

using namespace fesarm;

namespace {
std::shared_ptr<const HolzbaurArm> arm16() { return test::holzbaur_arm16(); }
std::shared_ptr<const Model> engine_model(bool with_muscles) {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  ModelSpec spec = make_holzbaur2005_spec(arm16(), reg);
  if (!with_muscles) spec.muscles.clear();
  return build_model(std::move(spec));
}
std::vector<Eigen::VectorXd> postures(int n, unsigned seed) { return test::holzbaur_random_postures(n, seed); }
class Passive final : public Controller {
 public:
  void compute(const ControllerInput&, ControllerOutput& out) const override { out.excitation.setZero(); }
};
// E = T + V at every sample: T from the engine (Simbody), V from the statics API.
struct EnergyObserver final : SampleObserver {
  const HolzbaurArm& arm;
  const Model& model;
  HolzbaurData hd;
  double E0 = 0, max_T = 0, max_drift = 0, q3_range = 0, q3_0 = 0;
  bool first = true;
  EnergyObserver(const HolzbaurArm& a, const Model& m) : arm(a), model(m), hd(make_holzbaur_data(a)) {}
  void on_sample(double, const ArmSystem& sys, const double* y) override {
    Data d = make_data(model);
    for (int i = 0; i < 5; ++i) {
      d.q[i] = y[i];
      d.u[i] = y[5 + i];
    }
    const double T = kinetic_energy_J(model, d);
    const double E = T + potential_energy_J(arm, hd, d.q);
    if (first) {
      E0 = E;
      q3_0 = d.q[3];
      first = false;
    }
    max_T = std::max(max_T, T);
    max_drift = std::max(max_drift, std::abs(E - E0));
    q3_range = std::max(q3_range, std::abs(d.q[3] - q3_0));
  }
};
}  // namespace

TEST_CASE("Holzbaur arm through simulate(): passive energy balance under gravity over 2 s at rtol 1e-8",
          "[holzbaur2005][engine][energy][slow]") {
  const auto model = engine_model(false);  // no muscles: a conservative system
  Passive ctrl;
  InitialCondition ic;
  ic.q_rad = (Eigen::VectorXd(5) << 0.4, 0.9, -0.5, 1.0, 0.3).finished();
  ic.u_radps = (Eigen::VectorXd(5) << 0.5, -0.3, 0.8, -1.0, 1.5).finished();
  SimulationSettings settings;
  settings.duration_s = 2.0;
  settings.output_interval_s = 0.01;
  settings.integrator.relative_tolerance = 1e-8;
  settings.integrator.absolute_tolerance = 1e-10;
  EnergyObserver obs(*arm16(), *model);
  simulate(*model, ctrl, ic, settings, &obs);
  INFO("max |E - E0| = " << obs.max_drift << " J, max kinetic energy " << obs.max_T << " J");
  CHECK(obs.max_drift < 1e-4 * obs.max_T);  // relative to the energy exchanged
  CHECK(obs.q3_range > 0.3);               // the arm swings: gravity did work
}

TEST_CASE("Holzbaur arm in the engine: Simbody gravity forces = -dV/dq, moment arms = the statics API",
          "[holzbaur2005][engine]") {
  const auto arm = arm16();
  auto hd = make_holzbaur_data(*arm);
  SECTION("gravity through the engine's forward dynamics: M(q) qdd = -dV/dq at rest") {
    const auto model = engine_model(false);
    Data d = make_data(*model);
    for (const Eigen::VectorXd& q : postures(20, 5)) {
      d.q = q;
      d.u.setZero();
      d.tau_Nm.setZero();
      compute_accelerations(*model, d);
      S::State& s = d.state;
      model->system().realize(s, S::Stage::Position);
      S::Matrix M_s;
      model->matter().calcM(s, M_s);
      Eigen::MatrixXd M(5, 5);
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) M(i, j) = M_s(i, j);
      const Eigen::VectorXd tau_gravity = M * d.udot;  // C(q, 0) = 0
      const auto g = gravity_torque_Nm(*arm, hd, q);    // -dV/dq, statics API (AD)
      const double h = 1e-6;
      for (int j = 0; j < 5; ++j) {
        CHECK(tau_gravity[j] == Approx(g[j]).margin(1e-9));
        // and -dV/dq by central differences of Simbody's own potential energy
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        auto V = [&](const Eigen::VectorXd& qq) {
          for (int i = 0; i < 5; ++i) s.updQ()[i] = qq[i];
          model->system().realize(s, S::Stage::Dynamics);
          return model->system().calcPotentialEnergy(s);
        };
        CHECK(tau_gravity[j] == Approx(-(V(qp) - V(qm)) / (2 * h)).margin(1e-6));
      }
    }
  }
  SECTION("moment arms of the engine's 16 muscle paths = compute_muscle_geometry = -dL/dq") {
    const auto model = engine_model(true);
    REQUIRE(model->num_muscles() == 16);
    Data d = make_data(*model);
    double worst = 0.0, worst_fd = 0.0;
    for (const Eigen::VectorXd& q : postures(20, 9)) {
      d.q = q;
      compute_muscle_paths(*model, d);
      compute_muscle_geometry(*arm, hd, q);
      worst = std::max(worst, (d.moment_arm_m - hd.moment_arm_m).cwiseAbs().maxCoeff());
      const double h = 1e-6;  // as holzbaur2005_moment_arms_equal_minus_dL_dq (iterative wraps: FD noise)
      for (int j = 0; j < 5; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const Eigen::VectorXd Lp = muscle_lengths_m(*arm, hd, qp), Lm = muscle_lengths_m(*arm, hd, qm);
        for (int i = 0; i < 16; ++i) worst_fd = std::max(worst_fd, std::abs(d.moment_arm_m(i, j) + (Lp[i] - Lm[i]) / (2 * h)));
      }
    }
    INFO("engine vs statics " << worst << " m, vs -dL/dq (central differences) " << worst_fd << " m");
    CHECK(worst < 1e-12);
    CHECK(worst_fd < 2e-6);
  }
}

TEST_CASE("holzbaur2005_path_set_equals_the_per_muscle_paths_bit_for_bit", "[holzbaur2005][engine]") {
  // The engine's one-pass path set (HolzbaurPathSet, with its per-q result
  // cache) against the 16 HolzbaurMusclePath::compute, exactly, at postures
  // visited in an order that repeats some (cache hits) and after a Data copy.
  const auto model = engine_model(true);
  REQUIRE(model->path_set() != nullptr);
  Data d = make_data(*model);
  const std::vector<Eigen::VectorXd> qs = postures(12, 21);
  int checked = 0;
  for (int k = 0; k < 24; ++k) {
    const Eigen::VectorXd& q = qs[static_cast<std::size_t>(k % 3 == 2 ? k / 3 : k / 2)];
    d.q = q;
    d.u = Eigen::VectorXd::Constant(5, 0.1 * k);
    compute_muscle_paths(*model, d);
    Data copy = d;  // the scratch is copied deeply; the copy gives the same results
    compute_muscle_paths(*model, copy);
    for (int i = 0; i < 16; ++i) {
      double L = 0, r[5];
      model->path(i).compute(q, L, r);
      CHECK(d.muscle_length_m[i] == L);
      CHECK(copy.muscle_length_m[i] == L);
      double speed = 0.0;
      for (int j = 0; j < 5; ++j) {
        CHECK(d.moment_arm_m(i, j) == r[j]);
        CHECK(copy.moment_arm_m(i, j) == r[j]);
        speed -= r[j] * d.u[j];
      }
      CHECK(d.muscle_speed_mps[i] == speed);
      ++checked;
    }
  }
  CHECK(checked == 24 * 16);
  // A path set that does not cover the spec's muscles is refused.
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  ModelSpec spec = make_holzbaur2005_spec(arm16(), reg);
  spec.muscles.pop_back();
  CHECK_THROWS_AS(build_model(std::move(spec)), std::invalid_argument);
}
