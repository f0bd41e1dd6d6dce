#include "studies/freeman_ilc/engine_trial.h"

#include <cmath>

#include "arm_models/freeman/freeman_model_spec.h"
#include "engine/controller_chain.h"

namespace fesarm {

void FreemanJointFriction::compute(const ControllerInput& in, ControllerOutput& out) const {
  out.tau_Nm[0] -= shoulder_.torque_Nm(in.u[0]);  // F1 of eq. (7)
  out.tau_Nm[1] -= elbow_.torque_Nm(in.u[1]);     // F2
}

void FreemanDisturbance::compute(const ControllerInput& in, ControllerOutput& out) const {
  out.tau_Nm[1] += amplitude_Nm_ * std::sin(2.0 * M_PI * frequency_Hz_ * in.time_s + phase_rad_);
}

std::shared_ptr<const Model> make_freeman_study_model(const FreemanStudy& s, double strength_scale) {
  FreemanTricepsConstants k = s.triceps;
  k.torque_max_Nm *= strength_scale;
  std::vector<MuscleUnit> muscles;
  muscles.push_back({make_freeman_triceps_muscle(k), make_freeman_triceps_path(k)});
  return build_model(make_freeman_spec(s.arm, std::move(muscles)));
}

namespace {
// "intersection_prev": the robot remembers the arm's posture at every sample,
// then the caller's observer sees the sample.
class RobotFollower final : public SampleObserver {
 public:
  RobotFollower(ImpedanceAssistance& robot, SampleObserver* next) : robot_(robot), next_(next) {}
  void on_sample(double t, const ArmSystem& system, const double* y) override {
    const Eigen::VectorXd& c = system.data().coordinates.c;
    robot_.follow(Eigen::Vector2d(c[0], c[1]));
    if (next_) next_->on_sample(t, system, y);
  }

 private:
  ImpedanceAssistance& robot_;
  SampleObserver* next_;
};
}  // namespace

SimulationStats simulate_freeman_trial(const FreemanContext& ctx, const FreemanTrialInputs& inputs,
                                       SampleObserver* observer, std::function<bool()> stop_requested) {
  const FreemanStudy& s = ctx.study;
  const Reference& ref = ctx.reference;
  if (!inputs.fes) throw std::invalid_argument("simulate_freeman_trial: no FES law");
  const Model& model = inputs.model ? *inputs.model : *ctx.model;
  ImpedanceAssistance robot = ctx.robot;  // per trial: "intersection_prev" keeps a state
  const bool follow = s.robot.shoulder_target == "intersection_prev";
  const Eigen::Vector2d q0(ref.q(0, 0), ref.q(0, 1));  // at rest at q*(0): the robot moved the arm there
  if (follow) robot.follow(q0);
  const FreemanJointFriction friction(s.shoulder_friction, s.elbow_friction);
  std::vector<const Controller*> chain{inputs.fes, &robot, &friction};
  if (inputs.extra) chain.push_back(inputs.extra);
  const ControllerChain controller(chain);
  InitialCondition ic;
  ic.q_rad = q0;
  ic.u_radps = Eigen::Vector2d::Zero();
  ic.initial_activation = inputs.initial_activation;
  SimulationSettings settings;
  settings.duration_s = ref.t_s.back();
  settings.output_interval_s = ref.Ts_s;
  settings.integrator = s.integrator;
  settings.step_coordinates = s.step_coordinates;
  settings.stop_requested = std::move(stop_requested);
  RobotFollower follower(robot, observer);
  return simulate(model, controller, ic, settings, follow ? &follower : observer);
}

SimulationStats run_engine_trial(const FreemanContext& ctx, const Model& model, const Eigen::VectorXd& v,
                                 SampleObserver* observer, std::function<bool()> stop_requested) {
  const LinearisingPD fes = make_trial_feedback(ctx, v);
  FreemanTrialInputs in;
  in.model = &model;
  in.fes = &fes;
  return simulate_freeman_trial(ctx, in, observer, std::move(stop_requested));
}

}  // namespace fesarm
