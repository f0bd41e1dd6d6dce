#pragma once
// Kinematics and statics of the Holzbaur arm as free functions over
// (arm, data, q); q = (elv_angle, shoulder_elv, shoulder_rot, elbow_flexion,
// pro_sup) in rad. Frames: T = thorax (ground; X anterior, Y up, Z lateral).
// Derivatives are exact (forward-mode automatic differentiation).
#include <array>

#include <Eigen/Core>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"

namespace fesarm {

using Matrix35d = Eigen::Matrix<double, 3, kHolzbaurDofs>;
using Matrix5d = Eigen::Matrix<double, kHolzbaurDofs, kHolzbaurDofs>;

// p_TE: the endpoint E (arm.endpoint_in_body(): 5th MCP joint centre
// projected on the pronation/supination axis, fixed in the ulna) in T (m).
Eigen::Vector3d endpoint_position_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);
// J = d p_TE / dq (m/rad), 3 x 5. The pro_sup column is 0 (E is on its axis).
Matrix35d endpoint_jacobian(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);
// dJ/dq_k (k = 0..4), each 3 x 5: element (i, j) of [k] = d^2 p_i / dq_j dq_k.
std::array<Matrix35d, kHolzbaurDofs> endpoint_jacobian_derivative(const HolzbaurArm& arm, HolzbaurData& data,
                                                                  const Eigen::VectorXd& q);
// Unit palm normal (palmar side) in T.
Eigen::Vector3d palm_normal(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);
// d(palm normal)/dq, 3 x 5.
Matrix35d palm_normal_jacobian(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// Gravitational potential energy V(q) = sum_s m_s g y_s (J) of Winter's segments.
double potential_energy_J(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);
// Generalised gravity force  tau_g = -dV/dq (N m): the torque gravity exerts
// on each coordinate. Liao's g(q) in eqs. (1)-(4) (M qdd + C + g = tau) is the
// torque that balances it: g_Liao(q) = -gravity_torque_Nm(q) = +dV/dq.
Eigen::Matrix<double, kHolzbaurDofs, 1> gravity_torque_Nm(const HolzbaurArm& arm, HolzbaurData& data,
                                                          const Eigen::VectorXd& q);
// d tau_g / dq = -d^2V/dq^2 (N m/rad), symmetric 5 x 5.
Matrix5d gravity_torque_derivative(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q);

// Pose of any body of the file in T (R_TB row-major 3x3, p_TB) at q.
struct BodyPose {
  Eigen::Matrix3d R_TB;
  Eigen::Vector3d p_TB;
};
BodyPose body_pose(const HolzbaurArm& arm, const Eigen::VectorXd& q, const std::string& body);

}  // namespace fesarm
