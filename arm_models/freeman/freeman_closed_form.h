#pragma once
// Closed-form model of the constrained arm, Freeman et al. eq. (1)-(6).
// q = [ϑu, ϑf]: ϑu is the horizontal angle of the upper arm's projection,
// ϑf the horizontal angle of the forearm relative to that projection
// (ϑf > 0: elbow bent, forearm rotated towards +ϑu). Hand Q at
// k(q) = [Lu cγ cu + Lf cuf, Lu cγ su + Lf suf].
#include <Eigen/Core>

#include "arm_models/freeman/freeman_arm_parameters.h"

namespace fesarm {

// Humeral rotation about the upper arm's axis that keeps the forearm
// horizontal: cos α = cf sγ / sqrt(1 - cf² cγ²) (eq. 1). Sign convention:
// α = atan2(-sf, cf sγ), so |α| is eq. (1) and α is smooth through ϑf = 0.
double freeman_alpha_rad(const FreemanArmParameters& p, double theta_f_rad);
double freeman_dalpha_dthetaf(const FreemanArmParameters& p, double theta_f_rad);  // -sγ/D
// Elbow angle β(ϑf) = arccos(-cf cγ) (eq. 2) and its derivatives.
double freeman_beta_rad(const FreemanArmParameters& p, double theta_f_rad);
double freeman_dbeta_dthetaf(const FreemanArmParameters& p, double theta_f_rad);  // -sf cγ/sqrt(D)
double freeman_d2beta_dthetaf2(const FreemanArmParameters& p, double theta_f_rad);
// Unit axis about which T_β acts, eq. (3), in the frame of Fig. 2 (rotated by ϑu).
Eigen::Vector3d freeman_elbow_axis(const FreemanArmParameters& p, double theta_f_rad);

// Inertia matrix B(q) of eq. (6). with_axial_cross_term adds the term the
// paper neglects: the upper arm spins about its axis at α̇ - sγ ϑ̇u, so its
// kinetic energy ½ Ie (α' ϑ̇f - sγ ϑ̇u)² couples ϑu and ϑf by
// b2 += -Ie sγ α' = +Ie sγ²/D (D = 1 - cf² cγ²). The exact Simbody model
// has it; its Ie sγ² share of b1 is inside I_u (inertia about the vertical).
Eigen::Matrix2d freeman_mass_matrix(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                    bool with_axial_cross_term = false);
// C(q, qdot) of eq. (5). c2 as derived from b3 (½ ∂b3/∂ϑf =
// -2 Ie sγ² cγ² cf sf / D³); the printed eq. (6) reads cf² cγ (a typo:
// it is not ½ ∂b3/∂ϑf). printed_c2 = true gives the printed form.
Eigen::Matrix2d freeman_coriolis_matrix(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& qdot,
                                        bool with_axial_cross_term = false,
                                        bool printed_c2 = false);
double freeman_c1(const FreemanArmParameters& p, double theta_f_rad);
double freeman_c2(const FreemanArmParameters& p, double theta_f_rad, bool printed = false);

// Direct kinematics x = k(q) (horizontal hand position, m) and J = ∂k/∂q
// (J^T is printed in eq. (5)), dJ/dt·qdot.
Eigen::Vector2d freeman_hand_position(const FreemanArmParameters& p, const Eigen::Vector2d& q);
Eigen::Matrix2d freeman_jacobian(const FreemanArmParameters& p, const Eigen::Vector2d& q);
Eigen::Vector2d freeman_jacobian_dot_qdot(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                          const Eigen::Vector2d& qdot);
// Inverse kinematics with ϑf > 0 (elbow-bent branch); throws std::domain_error
// if x is out of reach.
Eigen::Vector2d freeman_inverse_kinematics(const FreemanArmParameters& p, const Eigen::Vector2d& x);
// Maximum horizontal reach Lu cγ + Lf (ϑf = 0).
double freeman_max_reach_m(const FreemanArmParameters& p);

// Accelerations of eq. (4) with F = 0: B q̈ = τ - C q̇ - J^T h, τ = [0, T_β β'].
Eigen::Vector2d freeman_closed_form_accelerations(const FreemanArmParameters& p,
                                                  const Eigen::Vector2d& q,
                                                  const Eigen::Vector2d& qdot,
                                                  double T_beta_Nm, const Eigen::Vector2d& h_N,
                                                  bool with_axial_cross_term);

}  // namespace fesarm
