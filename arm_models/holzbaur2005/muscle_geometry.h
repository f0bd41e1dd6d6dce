#pragma once
// Muscle-path geometry of the Holzbaur arm as free functions over
// (arm, data, q): lengths, moment arms R(q) (r = -dL/dq), their derivatives
// dR/dq, lengthening speeds, posture-dependent maximum isometric force.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"

namespace fesarm {

// Fills data.q, data.length_m (m), data.moment_arm_m (muscles x 5, m or m/rad)
// and data.wraps_engaged. Exact derivatives (forward-mode AD).
void compute_muscle_geometry(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// compute_muscle_geometry without the previous-wrap memory whatever the
// option: every path a function of q alone (the engine's paths,
// HolzbaurMusclePath and HolzbaurPathSet).
void compute_stateless_muscle_geometry(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// compute_muscle_geometry plus data.gravity_torque_Nm (= -dV/dq, as
// gravity_torque_Nm() in arm_statics.h) from the same kinematics pass.
void compute_muscle_geometry_and_gravity(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// Lengths only (no derivatives).
Eigen::VectorXd muscle_lengths_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// dR/dq: element [k](i, j) = d r_ij / dq_k = -d^2 L_i / dq_j dq_k (m/rad).
std::array<Eigen::MatrixXd, kHolzbaurDofs> moment_arm_derivatives(const HolzbaurArm& arm, HolzbaurData& data,
                                                                  const Eigen::VectorXd& q);

// sum_i f_i d r_ij / dq_k (N m/rad), 5 x 5: the (dR^T/dq) f term of an
// intrinsic joint stiffness (Liao eq. 5) for muscle forces f (N, one per muscle).
Eigen::MatrixXd moment_arm_derivative_times_force(const HolzbaurArm& arm, HolzbaurData& data,
                                                  const Eigen::VectorXd& q, const Eigen::VectorXd& force_N);

// dL/dt = -R(q) qdot (m/s).
Eigen::VectorXd lengthening_speeds_mps(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& qdot);

// Posture-dependent maximum isometric force f0m(q) (N), per muscle. Rule
// (Schutte 1993 muscle of the file's <defaults>, rigid-pennation geometry
// l_M sin(alpha) = l_opt sin(alpha_0)): at full activation the fibre length
// l_M is found from the muscle-tendon equilibrium
//   F0 f_T((L_T - l_ts)/l_ts) = F0 (f_A(l_M/l_opt) + f_P(l_M/l_opt)) cos(alpha),
//   L = L_T + l_M cos(alpha),
// and f0m = F0 f_A(l_M/l_opt) cos(alpha): the largest active force the fibres
// transmit along the tendon at that posture (passive force excluded: Liao's
// f^m = alpha f0m(q)). F0 is the scaled force (50 % for the FES muscles).
// Also returns the normalised fibre length if requested.
Eigen::VectorXd max_isometric_force_N(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q,
                                      Eigen::VectorXd* normalised_fibre_length = nullptr);

// Names of the wraps engaged for muscle i at the last compute_muscle_geometry.
std::vector<std::string> engaged_wraps(const HolzbaurArm& arm, const HolzbaurData& data, int muscle);

}  // namespace fesarm
