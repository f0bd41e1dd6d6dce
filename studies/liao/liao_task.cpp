#include "studies/liao/liao_task.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "arm_models/holzbaur2005/muscle_geometry.h"

namespace fesarm {

Eigen::Matrix3d liao_R_TL() {
  Eigen::Matrix3d R;
  // columns: x_L (lateral) = Z_T, y_L (anterior) = X_T, z_L (up) = Y_T
  R << 0, 1, 0,
       0, 0, 1,
       1, 0, 0;
  return R;
}

Eigen::Vector3d liao_target_in_thorax_m(const LiaoTask& task) {
  Eigen::Vector3d p_OE_L = task.p_OE_L_m;
  if (task.target_is_tool_tip && task.f_des_L_N.norm() > 0)
    p_OE_L -= task.tool_length_m * task.f_des_L_N.normalized();
  return task.p_TO_m + liao_R_TL() * p_OE_L;
}
Eigen::Vector3d liao_force_in_thorax_N(const LiaoTask& task) { return liao_R_TL() * task.f_des_L_N; }

LiaoPostureParams liao_posture_params(const HolzbaurArm& arm, HolzbaurData& data,
                                      const Eigen::Matrix<double, 5, 1>& q5) {
  const Eigen::VectorXd q = q5;
  LiaoPostureParams p;
  p.q = q5;
  compute_muscle_geometry_and_gravity(arm, data, q);
  p.R_m = data.moment_arm_m;
  p.g_Nm = -data.gravity_torque_Nm;  // Liao's g = -tau_g
  p.dR_m = moment_arm_derivatives(arm, data, q);
  p.f0m_N = max_isometric_force_N(arm, data, q);
  p.dg_Nm = -gravity_torque_derivative(arm, data, q);
  p.J_m = endpoint_jacobian(arm, data, q);
  p.dJ_m = endpoint_jacobian_derivative(arm, data, q);
  p.V_J = potential_energy_J(arm, data, q);
  return p;
}

Eigen::Matrix<double, 5, 1> liao_posture_residual(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                                  double q2_rad, const Eigen::Matrix<double, 5, 1>& q5) {
  const Eigen::VectorXd q = q5;
  Eigen::Matrix<double, 5, 1> r;
  r.head<3>() = endpoint_position_m(arm, data, q) - liao_target_in_thorax_m(task);
  r(3) = palm_normal(arm, data, q)(1);  // Y_T component of the palm normal
  r(4) = q(1) - q2_rad;
  return r;
}

PostureSolution solve_liao_posture(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task, double q2_rad,
                                   const Eigen::Matrix<double, 5, 1>& q_guess, double tol, int max_iter) {
  PostureSolution s;
  s.q = q_guess;
  s.q(1) = q2_rad;
  Eigen::Matrix<double, 5, 1> r = liao_posture_residual(arm, data, task, q2_rad, s.q);
  for (s.iterations = 0; s.iterations < max_iter && r.norm() > tol; ++s.iterations) {
    const Eigen::VectorXd q = s.q;
    Eigen::Matrix<double, 5, 5> A;
    A.topRows<3>() = endpoint_jacobian(arm, data, q);
    A.row(3) = palm_normal_jacobian(arm, data, q).row(1);
    A.row(4).setZero();
    A(4, 1) = 1.0;
    const Eigen::Matrix<double, 5, 1> dq = A.fullPivLu().solve(-r);
    if (!dq.allFinite()) break;
    double step = 1.0;
    const double r0 = r.norm();
    for (int ls = 0; ls < 30; ++ls, step *= 0.5) {  // backtracking on |r|
      const Eigen::Matrix<double, 5, 1> qn = s.q + step * dq;
      const Eigen::Matrix<double, 5, 1> rn = liao_posture_residual(arm, data, task, q2_rad, qn);
      if (rn.norm() < (1.0 - 1e-4 * step) * r0 || ls == 29) {
        s.q = qn;
        r = rn;
        break;
      }
    }
  }
  s.residual_norm = r.norm();
  s.converged = s.residual_norm <= tol * 10;
  s.within_ranges = true;
  for (int i = 0; i < kHolzbaurDofs; ++i)
    if (s.q(i) < arm.range_min()[static_cast<std::size_t>(i)] - 1e-9 ||
        s.q(i) > arm.range_max()[static_cast<std::size_t>(i)] + 1e-9)
      s.within_ranges = false;
  return s;
}

double liao_elbow_side_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::Matrix<double, 5, 1>& q5) {
  const Eigen::VectorXd q = q5;
  const Eigen::Vector3d S = body_pose(arm, q, "humerus").p_TB;  // glenohumeral centre
  const Eigen::Vector3d El = body_pose(arm, q, "ulna").p_TB;    // elbow joint centre
  const Eigen::Vector3d E = endpoint_position_m(arm, data, q);
  Eigen::Vector3d n = (E - S).cross(Eigen::Vector3d::UnitY());
  if (n.norm() < 1e-12) return 0.0;
  n.normalize();
  if (n.z() < 0) n = -n;
  return n.dot(El - S);
}

double liao_range_violation_rad(const HolzbaurArm& arm, const Eigen::Matrix<double, 5, 1>& q) {
  double v = 0;
  for (int i = 0; i < kHolzbaurDofs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    v += std::max(0.0, arm.range_min()[k] - q(i)) + std::max(0.0, q(i) - arm.range_max()[k]);
  }
  return v;
}

PostureSolution solve_liao_posture_from_scratch(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                                double q2_rad) {
  const double d = M_PI / 180.0;
  PostureSolution best;
  best.residual_norm = INFINITY;
  double best_violation = INFINITY;
  for (double elv : {60.0, 90.0, 30.0, 120.0, 0.0, 150.0})
    for (double rot : {-30.0, 0.0, -60.0, 20.0, 45.0})
      for (double ps : {0.0, 60.0, -60.0}) {
        Eigen::Matrix<double, 5, 1> g;
        g << elv * d, q2_rad, rot * d, 90 * d, ps * d;
        PostureSolution s = solve_liao_posture(arm, data, task, q2_rad, g);
        if (!s.converged) {
          if (!best.converged && s.residual_norm < best.residual_norm) best = s;
          continue;
        }
        for (int i : {0, 2, 4}) s.q(i) = std::remainder(s.q(i), 2 * M_PI);  // (-pi, pi]
        if (s.q(3) < 0 || s.q(3) > M_PI) continue;
        const bool lateral = liao_elbow_side_m(arm, data, s.q) > 0;
        if (lateral != (task.branch == LiaoElbowBranch::lateral)) continue;
        const double v = liao_range_violation_rad(arm, s.q);
        if (!best.converged || v < best_violation) {
          s.within_ranges = v <= 1e-9;
          best = s;
          best_violation = v;
        }
      }
  return best;
}

}  // namespace fesarm
