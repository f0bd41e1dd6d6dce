#include "studies/liao/liao_controllers.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace fesarm {
namespace {

using Clock = std::chrono::steady_clock;

double lambda_max(const Matrix5d& K, Eigen::VectorXd* v) {
  const Matrix5d S = 0.5 * (K + K.transpose());  // K is symmetric up to round-off
  Eigen::SelfAdjointEigenSolver<Matrix5d> es(S);
  if (v) *v = es.eigenvectors().col(4);
  return es.eigenvalues()(4);
}

}  // namespace

double liao_min_potential_q2(const LiaoContext& ctx) {
  const LiaoNullSpace& ns = *ctx.null_space;
  HolzbaurData data = make_holzbaur_data(*ctx.arm);
  std::size_t best = 0;
  for (std::size_t k = 1; k < ns.nodes().size(); ++k)
    if (ns.node_params()[k].V_J < ns.node_params()[best].V_J) best = k;
  double a = ns.nodes()[best == 0 ? 0 : best - 1], b = ns.nodes()[std::min(best + 1, ns.nodes().size() - 1)];
  auto V = [&](double q2) { return liao_exact_params(*ctx.arm, data, ctx.task, ns, q2).V_J; };
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - r * (b - a), d = a + r * (b - a), fc = V(c), fd = V(d);
  while (b - a > 1e-6) {
    if (fc < fd) { b = d; d = c; fd = fc; c = b - r * (b - a); fc = V(c); }
    else { a = c; c = d; fc = fd; d = a + r * (b - a); fd = V(d); }
  }
  return 0.5 * (a + b);
}

Eigen::Matrix<double, 5, 1> liao_force_min_residual_Nm(const LiaoPostureParams& p, const Eigen::Vector3d& f,
                                                       Eigen::VectorXd* alpha_out) {
  const Eigen::MatrixXd A = p.R_m.transpose() * p.f0m_N.asDiagonal();
  const Eigen::VectorXd b = p.g_Nm + p.J_m.transpose() * f;
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const Eigen::VectorXd Atb = A.transpose() * b;
  const double L = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(AtA).eigenvalues().maxCoeff() * 1.0001 + 1e-12;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(A.cols()), y = a, a_prev = a;
  double t = 1;
  for (int it = 0; it < 100000; ++it) {  // FISTA; O(1/k^2) in the objective
    a = (y - (AtA * y - Atb) / L).cwiseMax(0.0).cwiseMin(1.0);
    const double tn = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
    y = a + ((t - 1) / tn) * (a - a_prev);
    if ((a - a_prev).norm() < 1e-13) break;
    a_prev = a;
    t = tn;
  }
  if (alpha_out) *alpha_out = a;
  return A * a - b;
}

void liao_finish_solution(const LiaoContext& ctx, LiaoSolution& sol) {
  HolzbaurData data = make_holzbaur_data(*ctx.arm);
  PostureSolution ps;
  sol.params = liao_exact_params(*ctx.arm, data, ctx.task, *ctx.null_space, sol.q2_rad, &ps);
  sol.q = ps.q;
  const Eigen::Vector3d f = liao_force_in_thorax_N(ctx.task);
  sol.cost = sol.alpha.squaredNorm();
  sol.force_residual_Nm = liao_force_residual_Nm(sol.params, sol.alpha, f).norm();
  sol.K = liao_joint_stiffness(sol.params, ctx.srs, sol.alpha, f, ctx.task.tool_length_m);
  sol.analysis = analyse_stiffness(sol.K);
}

LiaoSolution solve_liao_baseline(const LiaoContext& ctx, const LiaoControllerSettings& s, double q2) {
  const auto t0 = Clock::now();
  HolzbaurData data = make_holzbaur_data(*ctx.arm);
  const LiaoPostureParams p = liao_exact_params(*ctx.arm, data, ctx.task, *ctx.null_space, q2);
  const Eigen::Vector3d f = liao_force_in_thorax_N(ctx.task);
  const int m = static_cast<int>(p.f0m_N.size());
  const Eigen::MatrixXd A = p.R_m.transpose() * p.f0m_N.asDiagonal();  // eq. (4): A alpha = b
  const Eigen::VectorXd b = p.g_Nm + p.J_m.transpose() * f;
  IpoptProblem prob;
  prob.x_lower = Eigen::VectorXd::Zero(m);
  prob.x_upper = Eigen::VectorXd::Ones(m);
  prob.x0 = Eigen::VectorXd::Constant(m, s.initial_alpha);
  prob.g_lower = prob.g_upper = Eigen::VectorXd::Zero(kHolzbaurDofs);
  prob.f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  prob.grad_f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(2 * x); };
  prob.g = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(A * x - b); };
  prob.jac_g = [&](const Eigen::VectorXd&) { return A; };
  LiaoSolution sol;
  sol.controller = "baseline";
  sol.ipopt = solve_with_ipopt(prob, s.ipopt);
  sol.q2_rad = q2;
  sol.alpha = sol.ipopt.x.size() == m ? sol.ipopt.x : prob.x0;
  sol.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  liao_finish_solution(ctx, sol);
  return sol;
}

LiaoSolution solve_liao_proposed(const LiaoContext& ctx, const LiaoControllerSettings& s) {
  const auto t0 = Clock::now();
  const LiaoNullSpace& ns = *ctx.null_space;
  const Eigen::Vector3d f = liao_force_in_thorax_N(ctx.task);
  const int m = ctx.arm->num_muscles(), n = m + 1;
  const double l = ctx.task.tool_length_m;
  // parameters at q2: the spline, or (fixed q2, exact) the model at the exact posture
  const bool exact = s.fix_q2 && s.exact_at_fixed_q2;
  LiaoPostureParams fixed_params;
  if (exact) {
    HolzbaurData data = make_holzbaur_data(*ctx.arm);
    fixed_params = liao_exact_params(*ctx.arm, data, ctx.task, ns, s.initial_q2_rad);
  }
  auto params = [&](double q2, LiaoPostureParams* dp) {
    if (!exact) return ns.interpolate(q2, dp);
    if (dp) *dp = fixed_params;  // d/dq2 unused (q2 fixed): any finite values
    return fixed_params;
  };
  IpoptProblem prob;
  prob.x_lower = Eigen::VectorXd::Zero(n);
  prob.x_upper = Eigen::VectorXd::Ones(n);
  prob.x_lower(m) = std::isnan(s.q2_lower_rad) ? ns.q2_min() : std::max(ns.q2_min(), s.q2_lower_rad);
  prob.x_upper(m) = std::isnan(s.q2_upper_rad) ? ns.q2_max() : std::min(ns.q2_max(), s.q2_upper_rad);
  if (prob.x_upper(m) < prob.x_lower(m)) throw std::invalid_argument("Liao proposed: empty q2 window");
  if (s.fix_q2) prob.x_lower(m) = prob.x_upper(m) = s.initial_q2_rad;
  prob.x0 = Eigen::VectorXd::Constant(n, s.initial_alpha);
  if (s.x0_alpha.size() == m) prob.x0.head(m) = s.x0_alpha.cwiseMax(0.0).cwiseMin(1.0);
  prob.x0(m) = std::min(std::max(s.initial_q2_rad, prob.x_lower(m)), prob.x_upper(m));  // start inside the bounds
  prob.g_lower = Eigen::VectorXd::Zero(kHolzbaurDofs + 1);
  prob.g_upper = Eigen::VectorXd::Zero(kHolzbaurDofs + 1);
  prob.g_lower(kHolzbaurDofs) = -1e20;
  prob.g_upper(kHolzbaurDofs) = -s.stability_margin;
  prob.f = [m](const Eigen::VectorXd& x) { return x.head(m).squaredNorm(); };
  prob.grad_f = [m](const Eigen::VectorXd& x) {
    Eigen::VectorXd g = 2 * x;
    g(m) = 0;
    return g;
  };
  auto Ksum = [&](const Eigen::VectorXd& x) {
    const LiaoPostureParams p = params(x(m), nullptr);
    return Matrix5d(liao_joint_stiffness(p, ctx.srs, x.head(m), f, l).sum());
  };
  prob.g = [&](const Eigen::VectorXd& x) {
    const LiaoPostureParams p = params(x(m), nullptr);
    Eigen::VectorXd g(kHolzbaurDofs + 1);
    g.head(kHolzbaurDofs) = liao_force_residual_Nm(p, x.head(m), f);
    g(kHolzbaurDofs) = lambda_max(liao_joint_stiffness(p, ctx.srs, x.head(m), f, l).sum(), nullptr);
    return g;
  };
  prob.jac_g = [&](const Eigen::VectorXd& x) {
    LiaoPostureParams dp;
    const LiaoPostureParams p = params(x(m), &dp);
    const Eigen::VectorXd a = x.head(m);
    Eigen::MatrixXd Jg(kHolzbaurDofs + 1, n);
    // eq. (4) residual: d/dalpha_i = f0m_i r_i;  d/dq2 from the spline derivatives
    Jg.topLeftCorner(kHolzbaurDofs, m) = p.R_m.transpose() * p.f0m_N.asDiagonal();
    if (exact) {
      Jg.block(0, m, kHolzbaurDofs, 1).setZero();
    } else {
      Jg.block(0, m, kHolzbaurDofs, 1) = dp.R_m.transpose() * a.cwiseProduct(p.f0m_N) +
                                         p.R_m.transpose() * a.cwiseProduct(dp.f0m_N) - dp.g_Nm -
                                         dp.J_m.transpose() * f;
    }
    Eigen::VectorXd v;
    lambda_max(liao_joint_stiffness(p, ctx.srs, a, f, l).sum(), &v);
    for (int j = 0; j < n; ++j) {
      if (j == m && exact) {
        Jg(kHolzbaurDofs, j) = 0;
        continue;
      }
      const double h = j < m ? 1e-7 : 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const Matrix5d dK = (Ksum(xp) - Ksum(xm)) / (2 * h);
      Jg(kHolzbaurDofs, j) = v.dot(dK * v);
    }
    return Jg;
  };
  LiaoSolution sol;
  sol.controller = "proposed";
  sol.ipopt = solve_with_ipopt(prob, s.ipopt);
  if (sol.ipopt.x.size() == n) {
    sol.alpha = sol.ipopt.x.head(m);
    sol.q2_rad = sol.ipopt.x(m);
  } else {
    sol.alpha = prob.x0.head(m);
    sol.q2_rad = prob.x0(m);
  }
  if (s.polish_exact && !s.fix_q2 && sol.ipopt.success) {
    LiaoControllerSettings ps = s;
    ps.fix_q2 = true;
    ps.exact_at_fixed_q2 = true;
    ps.initial_q2_rad = sol.q2_rad;
    ps.x0_alpha = sol.alpha;
    LiaoSolution polished = solve_liao_proposed(ctx, ps);
    polished.spline_status = sol.ipopt.status_name;
    polished.spline_cost = sol.alpha.squaredNorm();
    polished.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return polished;
  }
  sol.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  liao_finish_solution(ctx, sol);
  return sol;
}

}  // namespace fesarm
