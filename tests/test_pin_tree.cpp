// The pin-tree fast path (engine/pin_tree.h) against Simbody's own forward
// dynamics on a 3-D branching tree with rotated joint frames, off-centre
// masses, full inertia tensors and oblique gravity; and the cases where the
// engine must fall back to Simbody.
#include <catch2/catch.hpp>

#include <random>

#include "engine/forward_dynamics.h"
#include "engine/simulate.h"

using namespace fesarm;

namespace {

S::MassProperties body_mass(double m, S::Vec3 com, S::Vec3 moments, S::Vec3 products) {
  // Central inertia with products, shifted to the body origin.
  const S::Inertia central(moments, products);
  return S::MassProperties(m, com, central.shiftFromMassCenter(com, m));
}

enum class Extra { none, spring, slider, constraint };

// Ground -> A -> B -> D and A -> C: four pins, none of them parallel.
std::shared_ptr<const Model> branching_tree(bool allow_pin_tree, Extra extra = Extra::none) {
  ModelSpec spec;
  spec.name = "branching_tree";
  spec.allow_pin_tree_dynamics = allow_pin_tree;
  spec.add_multibody = [extra](S::SimbodyMatterSubsystem& matter, S::GeneralForceSubsystem& forces) {
    S::Force::Gravity(forces, matter, S::Vec3(0.7, -9.81, 1.3));
    const S::Body::Rigid a(body_mass(2.0, S::Vec3(0.1, -0.2, 0.05), S::Vec3(0.05, 0.04, 0.03),
                                     S::Vec3(0.004, -0.002, 0.001)));
    const S::Body::Rigid b(body_mass(1.2, S::Vec3(0.0, -0.15, 0.02), S::Vec3(0.02, 0.01, 0.02),
                                     S::Vec3(0.001, 0.002, -0.003)));
    const S::Body::Rigid c(body_mass(0.5, S::Vec3(0.03, 0.1, -0.04), S::Vec3(0.006, 0.005, 0.004),
                                     S::Vec3(0.0, 0.0005, 0.0)));
    const S::Body::Rigid d(body_mass(0.8, S::Vec3(-0.05, -0.1, 0.0), S::Vec3(0.01, 0.012, 0.008),
                                     S::Vec3(-0.001, 0.0, 0.0015)));
    const S::Rotation R1(0.4, S::XAxis), R2(-0.9, S::YAxis), R3(S::BodyRotationSequence, 0.3, S::XAxis,
                                                               1.1, S::ZAxis);
    S::MobilizedBody::Pin A(matter.updGround(), S::Transform(R1, S::Vec3(0.1, 0.2, 0.0)), a,
                            S::Transform(R2, S::Vec3(0.0, 0.05, 0.0)));
    S::MobilizedBody::Pin B(A, S::Transform(R3, S::Vec3(0.0, -0.3, 0.1)), b,
                            S::Transform(R1, S::Vec3(0.02, 0.0, 0.0)));
    S::MobilizedBody::Pin C(A, S::Transform(R2, S::Vec3(0.1, 0.0, -0.05)), c, S::Transform());
    if (extra == Extra::slider) {
      S::MobilizedBody::Slider D(B, S::Transform(S::Vec3(0, -0.3, 0)), d, S::Transform());
    } else {
      S::MobilizedBody::Pin D(B, S::Transform(R3, S::Vec3(0, -0.3, 0)), d, S::Transform(R2));
    }
    if (extra == Extra::spring) S::Force::MobilityLinearSpring(forces, B, S::MobilizerQIndex(0), 5.0, 0.1);
    if (extra == Extra::constraint)
      S::Constraint::ConstantAngle(matter.updGround(), S::UnitVec3(S::XAxis), C, S::UnitVec3(S::YAxis));
  };
  spec.coordinate_names = {"a", "b", "c", "d"};
  return build_model(std::move(spec));
}

}  // namespace

TEST_CASE("pin tree: accelerations equal Simbody's on a 3-D branching tree with gravity", "[arm][pin_tree]") {
  auto fast = branching_tree(true);
  auto simbody = branching_tree(false);
  REQUIRE(fast->pin_tree() != nullptr);
  REQUIRE(simbody->pin_tree() == nullptr);
  REQUIRE(fast->pin_tree()->bodies.size() == 4);
  Data df = make_data(*fast), ds = make_data(*simbody);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), speed(-8.0, 8.0), torque(-15.0, 15.0);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    for (int i = 0; i < 4; ++i) {
      df.q[i] = ds.q[i] = angle(rng);
      df.u[i] = ds.u[i] = speed(rng);
      df.tau_Nm[i] = ds.tau_Nm[i] = torque(rng);
    }
    compute_accelerations(*fast, df);
    compute_accelerations(*simbody, ds);
    for (int i = 0; i < 4; ++i) {
      worst = std::max(worst, std::abs(df.udot[i] - ds.udot[i]) / (1.0 + std::abs(ds.udot[i])));
      CHECK(df.qdot[i] == ds.qdot[i]);
    }
  }
  INFO("worst relative difference " << worst);
  CHECK(worst < 1e-11);
}

TEST_CASE("pin tree: models it does not describe keep Simbody's dynamics", "[arm][pin_tree]") {
  // A force element other than gravity fails the check against Simbody; a
  // slider or a constraint is not a pin tree at all.
  for (Extra extra : {Extra::spring, Extra::slider, Extra::constraint}) {
    INFO("case " << static_cast<int>(extra));
    auto model = branching_tree(true, extra);
    CHECK(model->pin_tree() == nullptr);
  }
  // And the spring model's accelerations are still Simbody's (the spring acts).
  auto with_spring = branching_tree(true, Extra::spring), without = branching_tree(false);
  Data a = make_data(*with_spring), b = make_data(*without);
  a.q << 0.3, 0.5, -0.2, 0.1;
  b.q = a.q;
  compute_accelerations(*with_spring, a);
  compute_accelerations(*without, b);
  CHECK(std::abs(a.udot[1] - b.udot[1]) > 1e-3);
}

namespace {

class NoControl final : public Controller {
 public:
  void compute(const ControllerInput&, ControllerOutput& out) const override {
    out.excitation.setZero();
    out.tau_Nm.setZero();
  }
};

// Kinetic + gravitational potential energy from Simbody's own calculators.
class EnergyLog final : public SampleObserver {
 public:
  explicit EnergyLog(const Model& m) : model_(m), s_(m.default_state()) {}
  void on_sample(double, const ArmSystem& sys, const double*) override {
    for (int i = 0; i < model_.nq(); ++i) s_.updQ()[i] = sys.data().q[i];
    for (int i = 0; i < model_.nu(); ++i) s_.updU()[i] = sys.data().u[i];
    model_.system().realize(s_, S::Stage::Dynamics);
    energy_J.push_back(model_.system().calcEnergy(s_));
  }
  std::vector<double> energy_J;

 private:
  const Model& model_;
  S::State s_;
};

}  // namespace

TEST_CASE("pin tree: passive 3-D motion under gravity conserves energy to integrator tolerance",
          "[arm][pin_tree][integrator]") {
  // Integrates the fast path's accelerations; the energy is Simbody's, so a
  // wrong mass matrix, velocity-product or gravity term shows up as drift.
  auto model = branching_tree(true);
  REQUIRE(model->pin_tree() != nullptr);
  NoControl none;
  InitialCondition ic;
  ic.q_rad = Eigen::Vector4d(0.3, -0.8, 1.2, 0.4);
  ic.u_radps = Eigen::Vector4d(2.0, -3.0, 1.5, 4.0);
  double drift_loose = 0.0;
  for (double rtol : {1e-6, 1e-10}) {
    SimulationSettings s;
    s.duration_s = 2.0;
    s.output_interval_s = 0.01;
    s.integrator.relative_tolerance = rtol;
    s.integrator.absolute_tolerance = rtol * 1e-2;
    EnergyLog log(*model);
    simulate(*model, none, ic, s, &log);
    double scale = 0.0, worst = 0.0;
    for (double e : log.energy_J) scale = std::max(scale, std::abs(e));
    for (double e : log.energy_J) worst = std::max(worst, std::abs(e - log.energy_J.front()) / scale);
    INFO("rtol " << rtol << ": worst energy drift " << worst << " of " << scale << " J");
    CHECK(worst < 1e3 * rtol);
    if (rtol == 1e-6) drift_loose = worst;
    else CHECK(worst < drift_loose);  // tightening the tolerance shrinks the drift
  }
}
