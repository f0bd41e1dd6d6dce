#include "studies/liao/liao_stiffness.h"

#include <algorithm>
#include <numeric>

#include <Eigen/Eigenvalues>

namespace fesarm {

std::vector<SrsMuscleParams> liao_srs_params(const HolzbaurArm& arm, bool tendon_uses_file_F0) {
  std::vector<SrsMuscleParams> out;
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const HolzbaurMuscle& m = arm.muscle(i);
    SrsMuscleParams p;
    p.max_isometric_force_N = tendon_uses_file_F0 ? m.file_max_isometric_force_N : m.max_isometric_force_N;
    p.optimal_fibre_length_m = m.optimal_fibre_length_m;
    p.tendon_slack_length_m = m.tendon_slack_length_m;
    out.push_back(p);
  }
  return out;
}

Eigen::VectorXd liao_muscle_forces_N(const LiaoPostureParams& p, const Eigen::VectorXd& alpha) {
  return alpha.cwiseProduct(p.f0m_N);
}

Eigen::VectorXd liao_srs_stiffness_N_per_m(const std::vector<SrsMuscleParams>& srs, const Eigen::VectorXd& f) {
  Eigen::VectorXd k(f.size());
  for (int i = 0; i < f.size(); ++i)
    k(i) = srs_muscle_tendon_stiffness_N_per_m(srs[static_cast<std::size_t>(i)], std::max(f(i), 0.0));
  return k;
}

Eigen::Matrix3d liao_tool_stiffness_N_per_m(const Eigen::Vector3d& f, double l) {
  const double n = f.norm();
  if (n == 0) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d u = f / n;
  return n / l * (Eigen::Matrix3d::Identity() - u * u.transpose());  // eq. (9)
}

JointStiffness liao_joint_stiffness(const LiaoPostureParams& p, const std::vector<SrsMuscleParams>& srs,
                                    const Eigen::VectorXd& alpha, const Eigen::Vector3d& f_des, double l) {
  JointStiffness K;
  const Eigen::VectorXd f = liao_muscle_forces_N(p, alpha);
  const Eigen::VectorXd k = liao_srs_stiffness_N_per_m(srs, f);
  K.srs = -p.R_m.transpose() * k.asDiagonal() * p.R_m;  // eq. (5), term 1
  for (int c = 0; c < kHolzbaurDofs; ++c) {
    K.moment.col(c) = p.dR_m[static_cast<std::size_t>(c)].transpose() * f;       // eq. (5), term 2
    K.jacobian.col(c) = -p.dJ_m[static_cast<std::size_t>(c)].transpose() * f_des;  // eq. (8), term 1
  }
  K.gravity = -p.dg_Nm;                                                          // eq. (5), term 3
  K.tool = p.J_m.transpose() * liao_tool_stiffness_N_per_m(f_des, l) * p.J_m;    // eq. (8), term 2
  return K;
}

Eigen::Matrix<double, 5, 1> liao_force_residual_Nm(const LiaoPostureParams& p, const Eigen::VectorXd& alpha,
                                                   const Eigen::Vector3d& f_des) {
  return p.R_m.transpose() * liao_muscle_forces_N(p, alpha) - p.g_Nm - p.J_m.transpose() * f_des;  // eq. (4)
}

StiffnessAnalysis analyse_stiffness(const JointStiffness& K) {
  const Matrix5d S = K.sum();
  Eigen::EigenSolver<Eigen::MatrixXd> es(S);
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  std::vector<int> idx(5);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return lam(a).real() > lam(b).real(); });
  StiffnessAnalysis a;
  a.eigenvalues.resize(5);
  a.max_imag.resize(5);
  a.eigenvectors.resize(5, 5);
  a.P_int.resize(5);
  a.P_ext.resize(5);
  const Matrix5d Ki = K.intrinsic(), Ke = K.external();
  for (int j = 0; j < 5; ++j) {
    const int i = idx[static_cast<std::size_t>(j)];
    a.eigenvalues(j) = lam(i).real();
    a.max_imag(j) = std::abs(lam(i).imag());
    Eigen::VectorXd v = V.col(i).real();
    if (v.norm() > 0) v.normalize();
    a.eigenvectors.col(j) = v;
    a.P_int(j) = v.dot(Ki * v);  // eq. (15)
    a.P_ext(j) = v.dot(Ke * v);
    if (a.eigenvalues(j) > 0) ++a.positive_count;
  }
  return a;
}

}  // namespace fesarm
