#include "studies/liao/liao_reach.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "optimisation/ipopt_problem.h"

namespace fesarm {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The file's coordinate ranges as bounds; q2 (shoulder_elv) additionally
// within [lo2, hi2].
void range_bounds(const HolzbaurArm& arm, double lo2, double hi2, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  lo.resize(kHolzbaurDofs);
  hi.resize(kHolzbaurDofs);
  for (int i = 0; i < kHolzbaurDofs; ++i) {
    lo(i) = arm.range_min()[static_cast<std::size_t>(i)];
    hi(i) = arm.range_max()[static_cast<std::size_t>(i)];
  }
  lo(1) = std::max(lo(1), lo2);
  hi(1) = std::min(hi(1), hi2);
}

IpoptSettings posture_ipopt(const LiaoTask& task) {
  IpoptSettings s;
  s.linear_solver = task.linear_solver;
  s.tol = 1e-12;
  s.constr_viol_tol = 1e-12;
  s.max_iter = 200;
  return s;
}

Eigen::VectorXd clamp(const Eigen::VectorXd& x, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  return x.cwiseMax(lo).cwiseMin(hi);
}

}  // namespace

PostureSolution liao_solve_posture_in_ranges(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                             double q2_rad, const Eigen::Matrix<double, 5, 1>& q_ref, double tol) {
  PostureSolution s;
  s.q = q_ref;
  s.q(1) = q2_rad;
  s.residual_norm = INFINITY;
  IpoptProblem prob;
  range_bounds(arm, q2_rad, q2_rad, prob.x_lower, prob.x_upper);
  if (prob.x_lower(1) > prob.x_upper(1)) return s;  // q2 outside shoulder_elv's range
  const Eigen::VectorXd ref = s.q;
  const Eigen::Vector3d p_des = liao_target_in_thorax_m(task);
  prob.x0 = clamp(ref, prob.x_lower, prob.x_upper);
  prob.g_lower = prob.g_upper = Eigen::VectorXd::Zero(4);
  // root nearest the reference posture (the four equations have isolated roots)
  prob.f = [&](const Eigen::VectorXd& x) { return 0.5 * (x - ref).squaredNorm(); };
  prob.grad_f = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(x - ref); };
  prob.g = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(4);
    g.head<3>() = endpoint_position_m(arm, data, x) - p_des;  // L(q) = x_des
    g(3) = palm_normal(arm, data, x)(1);                       // palm vertical: normal . Y_T = 0
    return g;
  };
  prob.jac_g = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd J(4, kHolzbaurDofs);
    J.topRows<3>() = endpoint_jacobian(arm, data, x);
    J.row(3) = palm_normal_jacobian(arm, data, x).row(1);
    return J;
  };
  const IpoptOutcome out = solve_with_ipopt(prob, posture_ipopt(task));
  s.iterations = out.iterations;
  if (out.x.size() != kHolzbaurDofs) return s;
  s.q = out.x;
  s.residual_norm = liao_posture_residual(arm, data, task, q2_rad, s.q).norm();
  s.converged = out.success && s.residual_norm <= tol;
  s.within_ranges = liao_range_violation_rad(arm, s.q) <= 1e-9;
  return s;
}

PostureSolution liao_solve_posture_in_ranges_from_scratch(const HolzbaurArm& arm, HolzbaurData& data,
                                                          const LiaoTask& task, double q2_rad) {
  PostureSolution best;
  best.residual_norm = INFINITY;
  double best_interior = -INFINITY;
  for (double elv : {90.0, 60.0, 120.0, 20.0})
    for (double rot : {0.0, -45.0, 15.0})
      for (double elb : {100.0, 60.0})
        for (double ps : {0.0, -60.0, 60.0}) {
          Eigen::Matrix<double, 5, 1> g;
          g << elv * kDeg, q2_rad, rot * kDeg, elb * kDeg, ps * kDeg;
          PostureSolution s = liao_solve_posture_in_ranges(arm, data, task, q2_rad, g);
          if (!s.converged) {
            if (!best.converged && s.residual_norm < best.residual_norm) best = s;
            continue;
          }
          const bool lateral = liao_elbow_side_m(arm, data, s.q) > 0;
          if (lateral != (task.branch == LiaoElbowBranch::lateral)) continue;
          // distinct roots differ by far more than the solver tolerance; of
          // several, the most interior one (largest distance to a range limit)
          double interior = INFINITY;
          for (int i = 0; i < kHolzbaurDofs; ++i) {
            if (i == 1) continue;
            const auto k = static_cast<std::size_t>(i);
            interior = std::min({interior, s.q(i) - arm.range_min()[k], arm.range_max()[k] - s.q(i)});
          }
          if (!best.converged || interior > best_interior + 1e-9) {
            best = s;
            best_interior = interior;
          }
        }
  return best;
}

LiaoReach liao_reach_in_ranges(const HolzbaurArm& arm, const LiaoTask& task) {
  HolzbaurData data = make_holzbaur_data(arm);
  LiaoReach r;
  const Eigen::Vector3d p_des = liao_target_in_thorax_m(task);
  IpoptProblem prob;
  range_bounds(arm, task.q2_min_rad, task.q2_max_rad, prob.x_lower, prob.x_upper);
  r.q.setConstant(NAN);
  r.closest_L_m.setConstant(NAN);
  if (prob.x_lower(1) > prob.x_upper(1)) return r;
  prob.g_lower = prob.g_upper = Eigen::VectorXd::Zero(1);
  // min |L(q) - x_des|^2 s.t. palm vertical, q in the ranges
  prob.f = [&](const Eigen::VectorXd& x) { return (endpoint_position_m(arm, data, x) - p_des).squaredNorm(); };
  prob.grad_f = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(2.0 * endpoint_jacobian(arm, data, x).transpose() *
                           (endpoint_position_m(arm, data, x) - p_des));
  };
  prob.g = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, palm_normal(arm, data, x)(1)); };
  prob.jac_g = [&](const Eigen::VectorXd& x) { return Eigen::MatrixXd(palm_normal_jacobian(arm, data, x).row(1)); };
  const double mid2 = 0.5 * (prob.x_lower(1) + prob.x_upper(1));
  for (double elv : {90.0, 45.0, 120.0, 0.0})
    for (double q2 : {prob.x_lower(1) / kDeg + 5.0, mid2 / kDeg})
      for (double rot : {0.0, -45.0})
        for (double elb : {90.0, 120.0}) {
          Eigen::VectorXd x0(kHolzbaurDofs);
          x0 << elv * kDeg, q2 * kDeg, rot * kDeg, elb * kDeg, 0.0;
          prob.x0 = clamp(x0, prob.x_lower, prob.x_upper);
          const IpoptOutcome out = solve_with_ipopt(prob, posture_ipopt(task));
          ++r.starts;
          if (!out.success || out.x.size() != kHolzbaurDofs) continue;
          ++r.successful;
          const double d = std::sqrt(std::max(0.0, out.objective));
          if (d < r.distance_m) {
            r.distance_m = d;
            r.q = out.x;
          }
        }
  if (r.successful > 0) {
    const Eigen::VectorXd q = r.q;
    r.closest_L_m = liao_R_TL().transpose() * (endpoint_position_m(arm, data, q) - task.p_TO_m);
  }
  return r;
}

std::string liao_out_of_reach_message(const LiaoTask& task, const LiaoReach& reach) {
  std::ostringstream os;
  os.precision(4);
  auto v3 = [&](const Eigen::Vector3d& v) {
    std::ostringstream s;
    s.precision(4);
    s << '[' << v(0) << ", " << v(1) << ", " << v(2) << ']';
    return s.str();
  };
  os << "task out of the arm's reach inside its joint ranges: task.target_m = " << v3(task.p_OE_L_m) << " m";
  if (task.target_is_tool_tip)
    os << " (the tool tip, task.target_is_tool_tip = true, task.tool_length_m = " << task.tool_length_m
       << ", task.force_N = " << v3(task.f_des_L_N) << ")";
  os << " with task.incisura_jugularis_in_thorax_m = " << v3(task.p_TO_m)
     << ": no posture with the palm vertical, the coordinates inside the model file's ranges and null_space q2 in ["
     << task.q2_min_rad / kDeg << ", " << task.q2_max_rad / kDeg << "] deg puts the hand endpoint there; ";
  if (reach.successful == 0)
    os << "no reach solve succeeded (" << reach.starts << " starts)";
  else
    os << "it is out of reach by " << reach.distance_m << " m (closest endpoint " << v3(reach.closest_L_m)
       << " m in the task frame)";
  return os.str();
}

}  // namespace fesarm

namespace fesarm {

LiaoInRangeRun liao_in_range_nodes(const HolzbaurArm& arm, HolzbaurData& data, const LiaoTask& task,
                                   const std::vector<double>& q2, const LiaoReach& reach) {
  LiaoInRangeRun run;
  const int n = static_cast<int>(q2.size());
  run.solutions.resize(q2.size());
  if (n == 0 || !(reach.distance_m <= 1e-6)) return run;
  auto on_branch = [&](const PostureSolution& s) {
    return s.converged && s.within_ranges &&
           (liao_elbow_side_m(arm, data, s.q) > 0) == (task.branch == LiaoElbowBranch::lateral);
  };
  // seed: the node nearest the reach posture's q2, then its neighbours outwards
  int seed = 0;
  for (int k = 1; k < n; ++k)
    if (std::abs(q2[k] - reach.q(1)) < std::abs(q2[seed] - reach.q(1))) seed = k;
  int found = -1;
  for (int d = 0; d < std::min(n, 6) && found < 0; ++d)
    for (int k : {seed - d, seed + d}) {
      if (k < 0 || k >= n || found >= 0) continue;
      PostureSolution s = liao_solve_posture_in_ranges(arm, data, task, q2[k], reach.q);
      if (!on_branch(s) && d == 0) s = liao_solve_posture_in_ranges_from_scratch(arm, data, task, q2[k]);
      if (on_branch(s)) {
        run.solutions[k] = s;
        found = k;
      }
    }
  // fallback: the reach posture may lie on the other elbow branch (the
  // zero-distance postures form a curve, and which point of it the reach
  // solve returns is decided by rounding, e.g. the linear solver): every
  // candidate node from scratch, nearest first (the seed was above)
  for (int d = 1; d < std::min(n, 6) && found < 0; ++d)
    for (int k : {seed - d, seed + d}) {
      if (k < 0 || k >= n || found >= 0) continue;
      PostureSolution s = liao_solve_posture_in_ranges_from_scratch(arm, data, task, q2[k]);
      if (on_branch(s)) {
        run.solutions[k] = s;
        found = k;
      }
    }
  if (found < 0) return run;
  // why the run ends at node k: a posture exists but leaves the ranges
  // (named coordinates), or none exists (the target is out of reach there)
  auto why = [&](int k, const Eigen::Matrix<double, 5, 1>& q_prev) {
    const PostureSolution u = solve_liao_posture(arm, data, task, q2[k], q_prev);
    if (!u.converged || (liao_elbow_side_m(arm, data, u.q) > 0) != (task.branch == LiaoElbowBranch::lateral))
      return std::string("no posture on the branch at all (out of reach)");
    std::ostringstream os;
    os << "ranges:";
    for (int i = 0; i < kHolzbaurDofs; ++i) {
      const auto j = static_cast<std::size_t>(i);
      if (u.q(i) > arm.range_max()[j] + 1e-9)
        os << ' ' << arm.coordinate_names()[j] << " > " << arm.range_max()[j] / kDeg << " deg";
      if (u.q(i) < arm.range_min()[j] - 1e-9)
        os << ' ' << arm.coordinate_names()[j] << " < " << arm.range_min()[j] / kDeg << " deg";
    }
    return os.str();
  };
  run.lo = run.hi = found;
  run.limit_lo = run.limit_hi = "q2 range";
  for (int k = found + 1; k < n; ++k) {
    PostureSolution s = liao_solve_posture_in_ranges(arm, data, task, q2[k], run.solutions[k - 1].q);
    if (!on_branch(s)) { run.limit_hi = why(k, run.solutions[k - 1].q); break; }
    run.solutions[k] = s;
    run.hi = k;
  }
  for (int k = found - 1; k >= 0; --k) {
    PostureSolution s = liao_solve_posture_in_ranges(arm, data, task, q2[k], run.solutions[k + 1].q);
    if (!on_branch(s)) { run.limit_lo = why(k, run.solutions[k + 1].q); break; }
    run.solutions[k] = s;
    run.lo = k;
  }
  return run;
}

}  // namespace fesarm
