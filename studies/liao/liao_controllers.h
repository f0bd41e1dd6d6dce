#pragma once
// The two controllers of Liao et al. sec. V:
//  baseline (eq. 13): posture q_g of minimal gravitational potential energy
//    along the null space, then alpha = argmin |alpha|^2 s.t. eq. (4), bounds;
//  proposed (eq. 12): argmin over (alpha, q2) of |alpha|^2 s.t. eq. (4),
//    bounds and the stability constraint.
// Stability constraint (smooth form): K_sum is symmetric here (R = -dL/dq,
// the gravity Hessian and d2p/dq2 are symmetric), so eq. (10) is
// lambda_max(K_sum) < 0. We impose lambda_max(K_sum(alpha, q2)) <= -margin.
// lambda_max is an analytic function of (alpha, q2) wherever it is simple,
// with gradient v^T (dK/dx) v (v its unit eigenvector); dK/dx is taken by
// central differences of K (the splined parameters are C2 in q2).
#include <cmath>
#include <string>

#include "optimisation/ipopt_problem.h"
#include "studies/liao/liao_nullspace.h"
#include "studies/liao/liao_stiffness.h"

namespace fesarm {

struct LiaoControllerSettings {
  double stability_margin = 0.0;   // N m/rad, lambda_max <= -margin (paper: 0)
  double initial_q2_rad = 50.0 * M_PI / 180.0;
  double initial_alpha = 1e-4;     // 0.01 %
  bool fix_q2 = false;             // true: q2 = initial_q2_rad (stable activations at one posture)
  // with fix_q2: exact parameters at the posture (posture solve + model)
  // instead of the spline (no spline error in eq. 4 or K_sum)
  bool exact_at_fixed_q2 = false;
  // proposed: after the spline solve over (alpha, q2), re-solve alpha at the
  // optimum q2 with exact parameters (fix_q2 + exact_at_fixed_q2, warm start);
  // the reported solution then satisfies eq. (4) and the margin exactly
  bool polish_exact = true;
  // optional q2 bounds of the proposed solve (NaN: the tabulated range); the
  // study's proposed.q2_window_deg sets them around the baseline's q2
  double q2_lower_rad = NAN, q2_upper_rad = NAN;
  Eigen::VectorXd x0_alpha;        // optional initial activations (else initial_alpha)
  IpoptSettings ipopt;
};

struct LiaoSolution {
  std::string controller;          // "baseline" or "proposed"
  IpoptOutcome ipopt;              // status always reported
  double q2_rad = 0;
  Eigen::Matrix<double, 5, 1> q;
  Eigen::VectorXd alpha;
  double cost = 0;                 // |alpha|^2
  double force_residual_Nm = 0;    // |eq. (4)| at the exact posture
  double wall_time_s = 0;
  // proposed with polish_exact: the spline solve before the polish
  std::string spline_status;       // Ipopt status of the spline solve ("" if no polish)
  double spline_cost = NAN;        // its |alpha|^2
  LiaoPostureParams params;        // exact (posture solve) at q2
  JointStiffness K;                // at the exact posture
  StiffnessAnalysis analysis;
};

struct LiaoContext {
  const HolzbaurArm* arm = nullptr;
  LiaoTask task;
  const LiaoNullSpace* null_space = nullptr;
  std::vector<SrsMuscleParams> srs;
};

// q2 of minimal V along the null space (node scan + golden section on exact postures).
double liao_min_potential_q2(const LiaoContext& ctx);

// Activation problem at a fixed posture (eq. 13).
LiaoSolution solve_liao_baseline(const LiaoContext& ctx, const LiaoControllerSettings& s, double q2_rad);
// Eq. (12) over (alpha, q2) on the splined null space (then the exact polish,
// if s.polish_exact and the spline solve succeeded; the reported status is
// the polish's). s.x0_alpha, if sized, is the initial alpha (warm start).
LiaoSolution solve_liao_proposed(const LiaoContext& ctx, const LiaoControllerSettings& s);

// Feasibility diagnostic of eq. (4) at a posture: the residual A alpha - b
// (N m, per joint) of min |A alpha - b|^2 over 0 <= alpha <= 1 (A = R^T
// diag(f0m), b = g + J^T f_des; accelerated projected gradient, a convex
// problem). Zero (to ~1e-6 N m) iff force control is feasible there; when it
// is not, the vector says which joint torques cannot be met together.
Eigen::Matrix<double, 5, 1> liao_force_min_residual_Nm(const LiaoPostureParams& p, const Eigen::Vector3d& f_des_T_N,
                                                       Eigen::VectorXd* alpha = nullptr);

// Fills params/K/analysis/force residual of a solution at its q2 using exact parameters.
void liao_finish_solution(const LiaoContext& ctx, LiaoSolution& sol);

}  // namespace fesarm
