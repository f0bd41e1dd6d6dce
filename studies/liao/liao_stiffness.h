#pragma once
// Joint stiffness of the arm under FES (Liao et al. eqs. 5-9), sign
// convention K = d tau / d q (torque on the arm per joint displacement):
// stable <=> every Re(eig(K_int + K_ext)) < 0 (eq. 10).
//
//   K_int = -R^T K_SRS R + (dR/dq)^T f - dg/dq                         (eq. 5)
//   K_ext = -(dJ^T/dq) f_des + J^T K_tool J                             (eq. 8)
//   K_tool = |f_des|/l (I - u u^T), u = f_des/|f_des|  (= diag(|f|/l,|f|/l,0)
//            for f_des along z, eq. 9)
// With R = -dL/dq (a shortening muscle produces positive torque) a muscle
// lengthened by dq gains force K_SRS (-R dq), so its torque changes by
// -R^T K_SRS R dq: the SRS term is negative semidefinite (restoring). The
// paper prints "+R^T K R" with the opposite moment-arm sign; the physics and
// the paper's eigenvalues (mostly negative) are the same.
#include <Eigen/Core>

#include "muscles/short_range_stiffness.h"
#include "studies/liao/liao_task.h"

namespace fesarm {

std::vector<SrsMuscleParams> liao_srs_params(const HolzbaurArm& arm, bool tendon_uses_file_F0 = true);

// Muscle forces f = alpha .* f0m (eq. 3).
Eigen::VectorXd liao_muscle_forces_N(const LiaoPostureParams& p, const Eigen::VectorXd& alpha);

// k_SRS per muscle (N/m) at forces f.
Eigen::VectorXd liao_srs_stiffness_N_per_m(const std::vector<SrsMuscleParams>& srs, const Eigen::VectorXd& force_N);

struct JointStiffness {
  Matrix5d srs;      // -R^T K_SRS R
  Matrix5d moment;   // (dR/dq)^T f
  Matrix5d gravity;  // -dg/dq
  Matrix5d jacobian; // -(dJ^T/dq) f_des
  Matrix5d tool;     // J^T K_tool J
  Matrix5d intrinsic() const { return srs + moment + gravity; }
  Matrix5d external() const { return jacobian + tool; }
  Matrix5d sum() const { return intrinsic() + external(); }
};

Eigen::Matrix3d liao_tool_stiffness_N_per_m(const Eigen::Vector3d& f_des_T_N, double tool_length_m);

JointStiffness liao_joint_stiffness(const LiaoPostureParams& p, const std::vector<SrsMuscleParams>& srs,
                                    const Eigen::VectorXd& alpha, const Eigen::Vector3d& f_des_T_N,
                                    double tool_length_m);

// Force-control residual of eq. (4): R^T (alpha .* f0m) - g - J^T f_des (N m).
Eigen::Matrix<double, 5, 1> liao_force_residual_Nm(const LiaoPostureParams& p, const Eigen::VectorXd& alpha,
                                                   const Eigen::Vector3d& f_des_T_N);

// Eigen-decomposition of K_sum and the projections of eq. (15), sorted by
// eigenvalue (descending: the least stable first).
struct StiffnessAnalysis {
  Eigen::VectorXd eigenvalues;   // real parts
  Eigen::VectorXd max_imag;      // |imaginary parts|
  Eigen::MatrixXd eigenvectors;  // unit columns (real parts)
  Eigen::VectorXd P_int, P_ext;  // v_i^T K v_i
  int positive_count = 0;
};
StiffnessAnalysis analyse_stiffness(const JointStiffness& K);

}  // namespace fesarm
