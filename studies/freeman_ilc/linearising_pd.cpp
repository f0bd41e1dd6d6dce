#include "studies/freeman_ilc/linearising_pd.h"

#include <algorithm>
#include <cmath>

#include "arm_models/freeman/freeman_closed_form.h"

namespace fesarm {

double JointFrictionModel::torque_Nm(double qdot) const {
  return viscous_Nms_per_rad * qdot + coulomb_Nm * std::tanh(qdot / smoothing_radps);
}

LinearisingPD::LinearisingPD(const FreemanArmParameters& arm, const FreemanTricepsConstants& model,
                             const JointFrictionModel& f2, double Kp, double Kd, std::vector<double> v,
                             double Ts)
    : arm_(arm), model_(model), f2_(f2), Kp_(Kp), Kd_(Kd), v_(std::move(v)), Ts_(Ts) {}

namespace {
// The segment given if t lies on it (to round-off: the engine's output grid
// is this input's grid), else the one containing t.
std::size_t segment_of(double s, long segment, std::size_t n) {
  const double k = static_cast<double>(segment);
  const bool on_it = segment >= 0 && s >= k - 1e-9 && s <= k + 1.0 + 1e-9;
  return std::min(on_it ? static_cast<std::size_t>(segment) : static_cast<std::size_t>(s), n - 1);
}
}  // namespace

double LinearisingPD::v_rad(double t, long segment) const {
  const double s = std::max(t, 0.0) / Ts_;
  const std::size_t i = segment_of(s, segment, v_.size());
  if (i + 1 >= v_.size()) return v_.back();
  const double w = s - static_cast<double>(i);
  return v_[i] + w * (v_[i + 1] - v_[i]);
}

double LinearisingPD::vdot_radps(double t, long segment) const {
  const double s = std::max(t, 0.0) / Ts_;
  const std::size_t i = segment_of(s, segment, v_.size());
  if (i + 1 >= v_.size()) return 0.0;
  return (v_[i + 1] - v_[i]) / Ts_;
}

double LinearisingPD::w_Nm(double t, double thf, double thf_dot, long segment) const {
  const double w = Kp_ * (v_rad(t, segment) - thf) + Kd_ * (vdot_radps(t, segment) - thf_dot);  // C(s) = Kp + Kd s
  return w_open_loop_ ? w + w_open_loop_(t) : w;
}

void LinearisingPD::compute(const ControllerInput& in, ControllerOutput& out) const {
  const double thf = in.q[1], thf_dot = in.u[1];
  const double w = w_Nm(in.time_s, thf, thf_dot, in.output_interval);
  const double beta = freeman_beta_rad(arm_, thf), dbeta = freeman_dbeta_dthetaf(arm_, thf);
  const double beta_dot = dbeta * thf_dot;
  // g(ϑf) of eq. (20) with the velocity factor: β' F_a(β, β̇)
  const double gain = dbeta * freeman_fa_angle(model_, beta) * freeman_fa_velocity(model_, beta_dot);
  const double passive = freeman_fp_Nm(model_, beta, beta_dot) * dbeta;  // F_p mapped to ϑf
  double torque = 0.0;
  if (std::abs(gain) > 1e-9) torque = (f2_.torque_Nm(thf_dot) + w - passive) / gain;  // eq. (19)
  out.excitation[0] = freeman_h_irc_inverse(model_, torque);
}

}  // namespace fesarm
