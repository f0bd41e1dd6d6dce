#pragma once
// Electrically stimulated triceps of Freeman et al., eq. (9) (after Shue,
// Crago & Chizeck 1995): a torque about the elbow
//   T_β(β, β̇, u, t) = g(u, t) · F_a(β, β̇) + F_p(β, β̇),
// g = h_LAD * h_IRC(u): a static isometric recruitment curve h_IRC (N m)
// cascaded with critically damped second-order activation dynamics
// (Baratta & Solomonow 1990), ωn = 0.85π rad/s (paper, sec. 5.1):
//   g̈ + 2 ωn ġ + ωn² g = ωn² h_IRC(u).
// The paper fixes the structure and ωn; h_IRC, F_a, F_p are documented
// choices (config keys, docs/freeman_ilc.md):
//   h_IRC: zero below the threshold pulse width u_m, a smoothstep to T_max
//          at the saturation pulse width (strictly increasing, invertible above u_m);
//   F_a  = F_β(β) F_v(β̇): Gaussian moment-angle curve times a linear
//          moment-velocity factor 1 - c_v β̇ (clamped >= 0);
//   F_p  = -k_p (β - β_p) - c_p β̇ (passive elbow).
// Excitation in [0, 1] is the pulse width over its maximum (300 µs).
//
// Behind fesarm::MuscleModel the triceps is a "muscle" whose path length is
// L = L0 - r β (constant moment arm r about the elbow) so that its tendon
// force F = T_β / r gives the generalized torque T_β dβ/dq; β̇ comes from
// the path's lengthening speed (β̇ = -dL/dt / r). States: [g (N m), ġ (N m/s)].
#include "muscles/muscle_model.h"
#include "muscles/muscle_registry.h"

namespace fesarm {

struct FreemanTricepsConstants {
  double pulse_width_max_us = 300.0;       // excitation 1
  double threshold_us = 40.0;              // u_m: first response
  double saturation_us = 250.0;            // h_IRC reaches T_max
  double torque_max_Nm = 8.0;              // T_max of h_IRC
  double omega_n_radps = 0.85 * 3.14159265358979323846;  // ωn (paper)
  double fa_beta_opt_rad = 1.75;           // peak of the moment-angle curve
  double fa_width_rad = 1.2;               // its Gaussian width
  double fv_slope_s_per_rad = 0.15;        // c_v
  double passive_stiffness_Nm_per_rad = 0.5;  // k_p
  double passive_rest_rad = 1.0;           // β_p
  double passive_damping_Nms_per_rad = 0.05;  // c_p
  double moment_arm_m = 0.02;              // r of the path L = L0 - r β
  double length_at_zero_m = 0.30;          // L0
};

// The curves of eq. (9) as free functions.
double freeman_h_irc_Nm(const FreemanTricepsConstants& k, double excitation);
// Inverse of h_IRC on [0, T_max] -> [u_m, u_sat]/u_max; torques <= 0 map to
// the threshold u_m (the offset of Fig. 8), >= T_max to saturation.
double freeman_h_irc_inverse(const FreemanTricepsConstants& k, double torque_Nm);
double freeman_fa_angle(const FreemanTricepsConstants& k, double beta_rad);
double freeman_fa_velocity(const FreemanTricepsConstants& k, double beta_dot_radps);
double freeman_fp_Nm(const FreemanTricepsConstants& k, double beta_rad, double beta_dot_radps);

class FreemanTricepsMuscle final : public MuscleModel {
 public:
  static constexpr const char* kTypeName = "freeman_triceps";
  static MuscleTypeInfo type_info();

  FreemanTricepsMuscle(MuscleParameters params, FreemanTricepsConstants constants);

  std::string_view type_name() const override { return kTypeName; }
  const MuscleParameters& parameters() const override { return params_; }
  const FreemanTricepsConstants& constants() const { return k_; }
  int num_states() const override { return 2; }
  std::vector<std::string> state_names() const override;
  void derivatives(const double* x, double excitation, const MusclePathState& path,
                   double* xdot) const override;
  double force_N(const double* x, const MusclePathState& path) const override;
  double force_length_derivative_N_per_m(const double* x, const MusclePathState& path) const override;
  // activation = g / T_max; ġ = 0.
  void equilibrium_states(double activation, double length_m, double* x) const override;
  // activation = g / T_max; normalised_fibre_length reports β (rad).
  MuscleOutputs outputs(const double* x, const MusclePathState& path) const override;

  double beta_rad(double length_m) const { return (k_.length_at_zero_m - length_m) / k_.moment_arm_m; }
  double length_m(double beta_rad) const { return k_.length_at_zero_m - k_.moment_arm_m * beta_rad; }
  double beta_dot_radps(double lengthening_speed_mps) const { return -lengthening_speed_mps / k_.moment_arm_m; }
  // T_β of eq. (9) at activation states x, elbow angle β and speed β̇.
  double torque_Nm(const double* x, double beta_rad, double beta_dot_radps) const;

 private:
  MuscleParameters params_;
  FreemanTricepsConstants k_;
};


}  // namespace fesarm
