#include "muscles/freeman_triceps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fesarm {

double freeman_h_irc_Nm(const FreemanTricepsConstants& k, double excitation) {
  const double pw = std::clamp(excitation, 0.0, 1.0) * k.pulse_width_max_us;
  const double s = std::clamp((pw - k.threshold_us) / (k.saturation_us - k.threshold_us), 0.0, 1.0);
  return k.torque_max_Nm * s * s * (3.0 - 2.0 * s);
}

double freeman_h_irc_inverse(const FreemanTricepsConstants& k, double torque_Nm) {
  const double y = std::clamp(torque_Nm / k.torque_max_Nm, 0.0, 1.0);
  const double s = 0.5 - std::sin(std::asin(1.0 - 2.0 * y) / 3.0);  // inverse smoothstep
  return (k.threshold_us + s * (k.saturation_us - k.threshold_us)) / k.pulse_width_max_us;
}

double freeman_fa_angle(const FreemanTricepsConstants& k, double beta) {
  const double z = (beta - k.fa_beta_opt_rad) / k.fa_width_rad;
  return std::exp(-z * z);
}

double freeman_fa_velocity(const FreemanTricepsConstants& k, double beta_dot) {
  return std::max(0.0, 1.0 - k.fv_slope_s_per_rad * beta_dot);
}

double freeman_fp_Nm(const FreemanTricepsConstants& k, double beta, double beta_dot) {
  return -k.passive_stiffness_Nm_per_rad * (beta - k.passive_rest_rad) -
         k.passive_damping_Nms_per_rad * beta_dot;
}

MuscleTypeInfo FreemanTricepsMuscle::type_info() {
  MuscleTypeInfo info;
  info.name = kTypeName;
  info.description =
      "FES triceps of Freeman et al. eq. (9): h_IRC -> 2nd-order activation -> x F_a(beta, beta_dot) + F_p";
  const FreemanTricepsConstants d;
  info.constants = {
      {"pulse_width_max_us", d.pulse_width_max_us, 1.0, 1000.0, "us", "excitation 1; 300 us (REFERENCE §5: 0-300 us)"},
      {"threshold_us", d.threshold_us, 0.0, 500.0, "us", "u_m, first response; choice"},
      {"saturation_us", d.saturation_us, 1.0, 1000.0, "us", "h_IRC saturates; choice"},
      {"torque_max_Nm", d.torque_max_Nm, 0.01, 100.0, "N m", "T_max of h_IRC; choice (needed ~2-4 N m)"},
      {"omega_n_radps", d.omega_n_radps, 0.1, 100.0, "rad/s", "activation natural frequency; 0.85 pi (paper)"},
      {"fa_beta_opt_rad", d.fa_beta_opt_rad, 0.0, 3.2, "rad", "peak of F_beta; choice"},
      {"fa_width_rad", d.fa_width_rad, 0.05, 10.0, "rad", "width of F_beta; choice"},
      {"fv_slope_s_per_rad", d.fv_slope_s_per_rad, 0.0, 5.0, "s/rad", "moment-velocity slope c_v; choice"},
      {"passive_stiffness_Nm_per_rad", d.passive_stiffness_Nm_per_rad, 0.0, 50.0, "N m/rad", "k_p; choice"},
      {"passive_rest_rad", d.passive_rest_rad, 0.0, 3.2, "rad", "beta_p; choice"},
      {"passive_damping_Nms_per_rad", d.passive_damping_Nms_per_rad, 0.0, 10.0, "N m s/rad", "c_p; choice"},
      {"moment_arm_m", d.moment_arm_m, 1e-3, 0.2, "m", "r of the path L = L0 - r beta"},
      {"length_at_zero_m", d.length_at_zero_m, 0.01, 2.0, "m", "L0 of the path"},
  };
  info.make = [](const MuscleParameters& p, const NamedValues& v) {
    FreemanTricepsConstants k;
    k.pulse_width_max_us = v.at("pulse_width_max_us");
    k.threshold_us = v.at("threshold_us");
    k.saturation_us = v.at("saturation_us");
    k.torque_max_Nm = v.at("torque_max_Nm");
    k.omega_n_radps = v.at("omega_n_radps");
    k.fa_beta_opt_rad = v.at("fa_beta_opt_rad");
    k.fa_width_rad = v.at("fa_width_rad");
    k.fv_slope_s_per_rad = v.at("fv_slope_s_per_rad");
    k.passive_stiffness_Nm_per_rad = v.at("passive_stiffness_Nm_per_rad");
    k.passive_rest_rad = v.at("passive_rest_rad");
    k.passive_damping_Nms_per_rad = v.at("passive_damping_Nms_per_rad");
    k.moment_arm_m = v.at("moment_arm_m");
    k.length_at_zero_m = v.at("length_at_zero_m");
    return std::make_unique<FreemanTricepsMuscle>(p, k);
  };
  return info;
}

FreemanTricepsMuscle::FreemanTricepsMuscle(MuscleParameters params, FreemanTricepsConstants k)
    : params_(std::move(params)), k_(k) {
  if (!(k_.threshold_us < k_.saturation_us && k_.saturation_us <= k_.pulse_width_max_us))
    throw std::invalid_argument("freeman_triceps: need threshold_us < saturation_us <= pulse_width_max_us");
  if (!(k_.torque_max_Nm > 0.0 && k_.omega_n_radps > 0.0 && k_.moment_arm_m > 0.0 &&
        k_.fa_width_rad > 0.0))
    throw std::invalid_argument("freeman_triceps: T_max, omega_n, moment arm and F_a width must be > 0");
  if (k_.length_at_zero_m - k_.moment_arm_m * M_PI <= 0.0)
    throw std::invalid_argument("freeman_triceps: length_at_zero_m must exceed moment_arm_m * pi");
}

std::vector<std::string> FreemanTricepsMuscle::state_names() const {
  return {"activation_torque", "activation_torque_rate"};
}

void FreemanTricepsMuscle::derivatives(const double* x, double u, const MusclePathState&,
                                       double* xdot) const {
  const double wn = k_.omega_n_radps;
  xdot[0] = x[1];
  xdot[1] = wn * wn * (freeman_h_irc_Nm(k_, u) - x[0]) - 2.0 * wn * x[1];  // critically damped
}

double FreemanTricepsMuscle::torque_Nm(const double* x, double beta, double beta_dot) const {
  // eq. (9)
  return x[0] * freeman_fa_angle(k_, beta) * freeman_fa_velocity(k_, beta_dot) +
         freeman_fp_Nm(k_, beta, beta_dot);
}

double FreemanTricepsMuscle::force_N(const double* x, const MusclePathState& path) const {
  return torque_Nm(x, beta_rad(path.length_m), beta_dot_radps(path.lengthening_speed_mps)) / k_.moment_arm_m;
}

double FreemanTricepsMuscle::force_length_derivative_N_per_m(const double* x,
                                                             const MusclePathState& path) const {
  const double beta = beta_rad(path.length_m), h = 1e-6;
  const double bd = beta_dot_radps(path.lengthening_speed_mps);
  const double dT = (torque_Nm(x, beta + h, bd) - torque_Nm(x, beta - h, bd)) / (2.0 * h);
  return -dT / (k_.moment_arm_m * k_.moment_arm_m);  // dβ/dL = -1/r
}

void FreemanTricepsMuscle::equilibrium_states(double activation, double, double* x) const {
  if (!(activation >= 0.0 && activation <= 1.0))
    throw std::domain_error("muscle '" + params_.name + "': activation must be in [0, 1]");
  x[0] = activation * k_.torque_max_Nm;
  x[1] = 0.0;
}

MuscleOutputs FreemanTricepsMuscle::outputs(const double* x, const MusclePathState& path) const {
  return {x[0] / k_.torque_max_Nm, beta_rad(path.length_m), force_N(x, path)};
}


}  // namespace fesarm
