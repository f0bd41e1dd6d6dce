#pragma once
// Liao et al. "pushing with a stick" task on the Holzbaur arm: the task frame
// map, the muscular/kinematic parameters at a posture, and the 1-D kinematic
// null space q(q2) (endpoint at x_des, palm vertical; Liao sec. IV-B).
//
// Frames (monogram notation): T = Holzbaur thorax (X anterior, Y up,
// Z lateral/right); L = Liao's task frame (x lateral, y anterior, z up,
// origin O at the incisura jugularis). R_TL maps L components to T:
//   v_T = R_TL v_L = (v_L.y, v_L.z, v_L.x),   p_TX = p_TO + R_TL p_OX_L.
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "optimisation/ipopt_problem.h"

namespace fesarm {

// The two halves of the 1-D null space. For a given shoulder elevation the
// elbow lies on a circle about the shoulder-endpoint axis; the vertical plane
// through the glenohumeral centre and the endpoint cuts it into a lateral half
// (elbow out to the side) and a medial half (elbow swung across, for this
// target into the thorax). They meet at the lowest elbow position (the
// smallest reachable q2).
enum class LiaoElbowBranch { lateral, medial };

struct LiaoTask {
  Eigen::Vector3d p_OE_L_m{0.0, 0.27, -0.05};  // x_des in L (m)
  Eigen::Vector3d f_des_L_N{0.0, 0.0, 30.0};   // desired endpoint force in L (N)
  double tool_length_m = 0.1;
  Eigen::Vector3d p_TO_m{0.0, 0.0, 0.0};       // incisura jugularis in T (choice, see docs)
  double q2_min_rad = 0.0, q2_max_rad = 1.5707963267948966;
  // true: x_des is the tip of the tool (the hand endpoint is at
  // x_des - l * f_des/|f_des|); false: x_des is the hand endpoint.
  bool target_is_tool_tip = false;
  LiaoElbowBranch branch = LiaoElbowBranch::lateral;
  // true (issue 23): the model file's coordinate ranges are bounds of every
  // posture solve (Ipopt); false: the earlier Newton solve that ignores them
  // and only records the violation (null_space.joint_ranges = "ignored").
  bool joint_ranges_as_bounds = true;
  // Ipopt's linear solver in the posture solves (ipopt.linear_solver, as the controllers')
  IpoptLinearSolver linear_solver = IpoptLinearSolver::dense;
};

Eigen::Matrix3d liao_R_TL();
Eigen::Vector3d liao_target_in_thorax_m(const LiaoTask& task);  // p_TE_des (hand endpoint)
Eigen::Vector3d liao_force_in_thorax_N(const LiaoTask& task);   // f_des in T

// Everything eqs. (4), (5), (8) need at one posture.
struct LiaoPostureParams {
  Eigen::Matrix<double, 5, 1> q;
  Eigen::MatrixXd R_m;                                  // 16 x 5, r = -dL/dq
  std::array<Eigen::MatrixXd, kHolzbaurDofs> dR_m;      // [k] = dR/dq_k
  Eigen::VectorXd f0m_N;                                // f0m(q)
  Eigen::Matrix<double, 5, 1> g_Nm;                     // Liao's g(q) = +dV/dq
  Matrix5d dg_Nm;                                       // dg/dq (Liao's sign)
  Matrix35d J_m;                                        // d p_TE / dq
  std::array<Matrix35d, kHolzbaurDofs> dJ_m;            // [k] = dJ/dq_k
  double V_J = 0;                                       // gravitational PE
};

LiaoPostureParams liao_posture_params(const HolzbaurArm& arm, HolzbaurData& data,
                                      const Eigen::Matrix<double, 5, 1>& q);

// Residual of the 5 posture equations: p_TE(q) - p_TE_des (3), palm normal . Y_T
// (palm vertical, 1), q_1 - q2 (shoulder elevation fixed, 1).
Eigen::Matrix<double, 5, 1> liao_posture_residual(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                                  double q2_rad, const Eigen::Matrix<double, 5, 1>& q);

// Signed distance (m) of the elbow joint centre from the vertical plane
// through the glenohumeral centre and the hand endpoint; > 0: lateral side
// (the side the plane normal with a positive Z_T component points to).
double liao_elbow_side_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::Matrix<double, 5, 1>& q);

// Total violation (rad) of the file's coordinate ranges.
double liao_range_violation_rad(const HolzbaurArm& arm, const Eigen::Matrix<double, 5, 1>& q);

struct PostureSolution {
  Eigen::Matrix<double, 5, 1> q;
  bool converged = false;
  bool within_ranges = false;
  double residual_norm = 0;
  int iterations = 0;
};

// Damped Newton from q_guess (exact Jacobian); tolerance on the residual norm.
PostureSolution solve_liao_posture(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task, double q2_rad,
                                   const Eigen::Matrix<double, 5, 1>& q_guess, double tol = 1e-11, int max_iter = 50);

// Newton from a grid of starts; the angles of each converged posture are
// wrapped into (-180, 180] deg; postures with the elbow flexion outside
// [0, 180] deg or on the other branch than task.branch are rejected; of the
// rest the one with the smallest range violation is returned (converged =
// false if none).
PostureSolution solve_liao_posture_from_scratch(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                                double q2_rad);

}  // namespace fesarm
