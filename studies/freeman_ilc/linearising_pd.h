#pragma once
// FES feedback of Freeman et al. sec. 5.1 (Fig. 6, 8): a PD controller
// C(s) = Kp + Kd s on e = v - ϑf supplies w to the linearising controller
//   u = h_IRC^{-1}( (F2(ϑf, ϑ̇f) + w) · (-sqrt(1 - cf² cγ²)) / (sf cγ F_a(β, β̇)) )   (eq. 19)
// extended by the passive torque of eq. (9) mapped to ϑf (-F_p β'), which
// the paper folds into F2 (sec. 3.2). v(t) is the ILC input (samples at Ts,
// linearly interpolated; v replaces ϑf* as in eq. (22)).
#include <functional>
#include <vector>

#include "arm_models/freeman/freeman_arm_parameters.h"
#include "engine/controller.h"
#include "muscles/freeman_triceps.h"

namespace fesarm {

struct JointFrictionModel {  // F_i(ϑ, ϑ̇) = b ϑ̇ + T_c tanh(ϑ̇/ε): piecewise-linear in the limit (eq. 7)
  double viscous_Nms_per_rad = 0.0;
  double coulomb_Nm = 0.0;
  double smoothing_radps = 0.01;
  double torque_Nm(double qdot) const;
};

class LinearisingPD final : public Controller {
 public:
  LinearisingPD(const FreemanArmParameters& arm, const FreemanTricepsConstants& model,
                const JointFrictionModel& elbow_friction_model, double Kp, double Kd,
                std::vector<double> v_rad, double Ts_s);
  void compute(const ControllerInput& in, ControllerOutput& out) const override;
  // v on its segment [t_i, t_i+1], i = the segment containing t, or
  // segment (>= 0, the engine's output interval: ControllerInput::output_interval)
  double v_rad(double t, long segment = -1) const;
  double vdot_radps(double t, long segment = -1) const;
  double w_Nm(double t, double thf, double thf_dot, long segment = -1) const;  // PD output (+ open-loop w)
  // An open-loop input added to w (Fig. 7: the linearised plant driven by a
  // given w with Kp = Kd = 0). Empty = none.
  void set_open_loop_w(std::function<double(double)> w) { w_open_loop_ = std::move(w); }

 private:
  FreemanArmParameters arm_;
  FreemanTricepsConstants model_;
  JointFrictionModel f2_;
  double Kp_, Kd_;
  std::vector<double> v_;
  double Ts_;
  std::function<double(double)> w_open_loop_;
};

}  // namespace fesarm
