#include "tests/freeman/minimal_coordinate_plant.h"

#include <cmath>

#include <Eigen/LU>

#include "arm_models/freeman/freeman_closed_form.h"

namespace fesarm {

FreemanPlant::FreemanPlant(const FreemanSimbodyArm& arm, const FreemanTricepsMuscle& triceps,
                           const PlantOptions& options, const LinearisingPD& fes, const ImpedanceAssistance& robot)
    : arm_(arm),
      triceps_(triceps),
      opt_(options),
      fes_(fes),
      robot_(robot),
      state_(arm.default_state()),
      q_(2),
      u_(2),
      excitation_(1),
      tau_(2) {}

PlantOutputs FreemanPlant::outputs(double t, const double* y, long interval) {
  const FreemanArmParameters& p = arm_.parameters();
  q_ << y[0], y[1];
  u_ << y[2], y[3];
  excitation_.setZero();
  tau_.setZero();
  ControllerInput in{t, q_, u_, nullptr, interval};
  ControllerOutput out{excitation_, tau_};
  fes_.compute(in, out);
  robot_.compute(in, out);
  const double beta = freeman_beta_rad(p, y[1]), beta_dot = freeman_dbeta_dthetaf(p, y[1]) * y[3];
  const double passive = freeman_fp_Nm(triceps_.constants(), beta, beta_dot);
  PlantOutputs o;
  o.excitation = excitation_[0];
  o.T_beta_Nm = opt_.strength_scale * (triceps_.torque_Nm(y + 4, beta, beta_dot) - passive) + passive;
  o.w_Nm = fes_.w_Nm(t, y[1], y[3], interval);
  o.robot_tau_Nm = Eigen::Vector2d(tau_[0], tau_[1]);
  return o;
}

int FreemanPlant::rhs(double t, const double* y, double* ydot) {
  const FreemanArmParameters& p = arm_.parameters();
  const PlantOutputs o = outputs(t, y);
  Eigen::Vector2d tau = o.robot_tau_Nm;
  tau[0] -= opt_.shoulder_friction.torque_Nm(y[2]);  // F1 of eq. (7)
  tau[1] -= opt_.elbow_friction.torque_Nm(y[3]);     // F2
  if (opt_.disturbance_Nm) tau[1] += opt_.disturbance_Nm(t);
  const Eigen::Vector2d q(y[0], y[1]), qd(y[2], y[3]);
  arm_.set_minimal_state(state_, q, qd);
  Eigen::Vector2d qdd = arm_.accelerations(state_, tau, o.T_beta_Nm, Eigen::Vector2d::Zero());
  const Eigen::Matrix2d KM = robot_.virtual_inertia();
  if (KM.norm() > 0.0) {
    const Eigen::Matrix2d B = arm_.reduced_mass_matrix(state_);
    qdd = (B + KM).lu().solve(B * qdd);  // robot-rendered inertia -K_M q̈ (eq. 13)
  }
  ydot[0] = y[2];
  ydot[1] = y[3];
  ydot[2] = qdd[0];
  ydot[3] = qdd[1];
  const double L = triceps_.length_m(freeman_beta_rad(p, y[1]));
  const double Ldot = -triceps_.constants().moment_arm_m * freeman_dbeta_dthetaf(p, y[1]) * y[3];
  triceps_.derivatives(y + 4, o.excitation, MusclePathState{L, Ldot}, ydot + 4);
  return 0;
}

TrialResult minimal_coordinate_trial(const FreemanContext& ctx, const Eigen::VectorXd& v) {
  const FreemanStudy& s = ctx.study;
  const Reference& ref = ctx.reference;
  const int N = ref.N;
  const FreemanSimbodyArm arm(s.arm);
  LinearisingPD fes = make_trial_feedback(ctx, v);
  PlantOptions opt;
  opt.shoulder_friction = s.shoulder_friction;
  opt.elbow_friction = s.elbow_friction;
  FreemanPlant plant(arm, *ctx.triceps, opt, fes, ctx.robot);
  std::vector<double> y(6, 0.0);
  y[0] = ref.q(0, 0);
  y[1] = ref.q(0, 1);
  // CVODE as before issue 26 (the study's default is now ERK on the engine's
  // coordinates with the sample intervals known; this oracle stays independent of that)
  IntegratorSettings is = s.integrator;
  is.method = "cvode";
  is.stop_at_outputs = false;
  auto integ = make_integrator(is, plant);
  integ->initialize(0.0, y.data());
  TrialResult r;
  for (Eigen::VectorXd* vec : {&r.t_s, &r.thu, &r.thf, &r.excitation}) vec->resize(N + 1);
  double sum_hand = 0, sum_thf = 0;
  for (int k = 0; k <= N; ++k) {
    const double t = ref.t_s[static_cast<std::size_t>(k)];
    if (k > 0) integ->advance(t, y.data());
    r.t_s[k] = t;
    r.thu[k] = y[0];
    r.thf[k] = y[1];
    r.excitation[k] = plant.outputs(t, y.data(), k).excitation;
    if (k > 0) {
      const Eigen::Vector2d xr(ref.x(k, 0), ref.x(k, 1));
      sum_hand += 1e6 * (xr - freeman_hand_position(s.arm, Eigen::Vector2d(y[0], y[1]))).squaredNorm();
      sum_thf += std::pow(ref.q(k, 1) - y[1], 2);
    }
  }
  r.rms_hand_error_mm = std::sqrt(sum_hand / N);
  r.rms_thf_error_deg = std::sqrt(sum_thf / N) * 180.0 / M_PI;
  return r;
}

}  // namespace fesarm
