#pragma once
// A test oracle, not the study's plant (the study runs on the engine,
// studies/freeman_ilc/engine_trial.h): the study's former plant, kept as an
// independent formulation to compare the engine's trials with.
// The full nonlinear plant of a trial as an OdeProblem in the minimal
// coordinates (the constraint holds by construction, see
// freeman_simbody_arm.h): y = [ϑu, ϑf, ϑ̇u, ϑ̇f | triceps states (g, ġ)].
// Per evaluation: Simbody constrained dynamics with the triceps torque T_β
// on the elbow, the robot's generalized forces (impedance controller), joint
// friction and an optional disturbance torque on ϑf; the robot's added
// inertia K_Mq (eq. 12) is rendered implicitly: (B + K_M) q̈ = B q̈₀.
#include <functional>

#include <Eigen/Core>

#include "arm_models/freeman/freeman_simbody_arm.h"
#include "engine/integrator.h"
#include "muscles/freeman_triceps.h"
#include "studies/freeman_ilc/impedance_assistance.h"
#include "studies/freeman_ilc/linearising_pd.h"
#include "studies/freeman_ilc/ilc_trial.h"

namespace fesarm {

struct PlantOptions {
  JointFrictionModel shoulder_friction, elbow_friction;
  double strength_scale = 1.0;  // × active triceps torque (fatigue study)
  std::function<double(double)> disturbance_Nm;  // on ϑf; empty = none
};

struct PlantOutputs {
  double excitation = 0, T_beta_Nm = 0, w_Nm = 0;
  Eigen::Vector2d robot_tau_Nm = Eigen::Vector2d::Zero();
};

class FreemanPlant final : public OdeProblem {
 public:
  FreemanPlant(const FreemanSimbodyArm& arm, const FreemanTricepsMuscle& triceps, const PlantOptions& options,
               const LinearisingPD& fes, const ImpedanceAssistance& robot);
  int size() const override { return 6; }
  int rhs(double t, const double* y, double* ydot) override;
  // interval >= 0: the ILC input's segment (ControllerInput::output_interval;
  // a sample t_k records the segment it opens, as the engine's trial does)
  PlantOutputs outputs(double t, const double* y, long interval = -1);

 private:
  const FreemanSimbodyArm& arm_;
  const FreemanTricepsMuscle& triceps_;
  PlantOptions opt_;
  const LinearisingPD& fes_;
  const ImpedanceAssistance& robot_;
  S::State state_;
  Eigen::VectorXd q_, u_, excitation_, tau_;
};

// A trial of run_trial() (no perturbations) on this plant: ϑu, ϑf, the
// excitation and the RMS errors at the ILC samples.
TrialResult minimal_coordinate_trial(const FreemanContext& ctx, const Eigen::VectorXd& v);

}  // namespace fesarm
