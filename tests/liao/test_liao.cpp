// Liao stability study (issue 5): SRS/tendon stiffness, the stiffness terms
// of eqs. (5) and (8) against finite differences of the static torque
// balance, the null-space posture, the Ipopt controllers and config errors.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <Eigen/Eigenvalues>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "studies/liao/liao_study.h"

using namespace fesarm;

namespace {

std::shared_ptr<const HolzbaurArm> test_arm() {
  static std::shared_ptr<const HolzbaurArm> arm = [] {
    HolzbaurArmOptions o;
    o.osim_path = holzbaur2005_default_osim_path();
    return HolzbaurArm::load(o);
  }();
  return arm;
}

Eigen::Matrix<double, 5, 1> test_q() {
  Eigen::Matrix<double, 5, 1> q;
  q << 0.9, 0.5, -0.3, 1.4, 0.2;
  return q;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / std::max(b.norm(), 1e-12); }

// Central-difference Jacobian of a torque function of q.
template <class F>
Matrix5d fd_jacobian(F tau, const Eigen::Matrix<double, 5, 1>& q0, double h = 1e-6) {
  Matrix5d K;
  for (int k = 0; k < 5; ++k) {
    Eigen::Matrix<double, 5, 1> qp = q0, qm = q0;
    qp(k) += h;
    qm(k) -= h;
    K.col(k) = (tau(qp) - tau(qm)) / (2 * h);
  }
  return K;
}

}  // namespace

TEST_CASE("liao_srs_series_stiffness_and_zajac_tendon", "[liao]") {
  SrsMuscleParams p{400.0, 0.1, 0.2};
  // eq. (7): k_m = gamma f / L0
  CHECK(srs_fibre_stiffness_N_per_m(p, 100.0) == Approx(23.4 * 100.0 / 0.1));
  // eq. (6): series combination, 0 at zero force, below both springs
  const double km = srs_fibre_stiffness_N_per_m(p, 100.0), kt = tendon_stiffness_N_per_m(p, 100.0);
  double dk = 0;
  const double k = srs_muscle_tendon_stiffness_N_per_m(p, 100.0, &dk);
  CHECK(k == Approx(km * kt / (km + kt)));
  CHECK(k < std::min(km, kt));
  CHECK(srs_muscle_tendon_stiffness_N_per_m(p, 0.0) == 0.0);
  const double h = 1e-4;
  CHECK(dk == Approx((srs_muscle_tendon_stiffness_N_per_m(p, 100.0 + h) -
                      srs_muscle_tendon_stiffness_N_per_m(p, 100.0 - h)) / (2 * h)).epsilon(1e-6));
  // tendon: secant slopes of the Zajac table within 12 %, linear slope 37.5 at high force
  const auto& t = zajac_tendon_table();
  for (std::size_t i = 2; i < t.size(); ++i) {
    const double secant = (t[i].second - t[i - 1].second) / (t[i].first - t[i - 1].first);
    CHECK(zajac_tendon_normalised_stiffness(0.5 * (t[i].second + t[i - 1].second)) == Approx(secant).epsilon(0.12));
  }
  CHECK(zajac_tendon_normalised_stiffness(1.0) == Approx(37.5).epsilon(0.01));
  CHECK(tendon_stiffness_N_per_m(p, 400.0) == Approx(400.0 / 0.2 * 37.5).epsilon(0.01));
}

TEST_CASE("liao_stiffness_terms_match_fd_of_torque_balance", "[liao]") {
  const auto arm = test_arm();
  HolzbaurData data = make_holzbaur_data(*arm);
  const Eigen::Matrix<double, 5, 1> q0 = test_q();
  const LiaoPostureParams p = liao_posture_params(*arm, data, q0);
  const auto srs = liao_srs_params(*arm);
  Eigen::VectorXd alpha = Eigen::VectorXd::LinSpaced(arm->num_muscles(), 0.05, 0.6);
  const Eigen::Vector3d f_des(3.0, 30.0, -5.0);
  const double l = 0.1;
  const JointStiffness K = liao_joint_stiffness(p, srs, alpha, f_des, l);
  const Eigen::VectorXd f = liao_muscle_forces_N(p, alpha);
  // (dR/dq)^T f: torque R(q)^T f at fixed fibre forces
  const Matrix5d Km = fd_jacobian([&](const Eigen::Matrix<double, 5, 1>& q) {
    compute_muscle_geometry(*arm, data, Eigen::VectorXd(q));
    return Eigen::Matrix<double, 5, 1>(data.moment_arm_m.transpose() * f);
  }, q0);
  CHECK(rel(K.moment, Km) < 1e-6);
  // -dg/dq: the torque -g(q)
  const Matrix5d Kg = fd_jacobian([&](const Eigen::Matrix<double, 5, 1>& q) {
    return Eigen::Matrix<double, 5, 1>(gravity_torque_Nm(*arm, data, Eigen::VectorXd(q)));
  }, q0);
  CHECK(rel(K.gravity, Kg) < 1e-6);
  // -(dJ^T/dq) f_des: the reaction torque -J(q)^T f_des
  const Matrix5d Kj = fd_jacobian([&](const Eigen::Matrix<double, 5, 1>& q) {
    return Eigen::Matrix<double, 5, 1>(-endpoint_jacobian(*arm, data, Eigen::VectorXd(q)).transpose() * f_des);
  }, q0);
  CHECK(rel(K.jacobian, Kj) < 1e-6);
  // -R^T K_SRS R: torque of the muscle forces f + K_SRS (L(q) - L(q0)) through R(q0)
  const Eigen::VectorXd L0 = muscle_lengths_m(*arm, data, Eigen::VectorXd(q0));
  const Eigen::VectorXd k = liao_srs_stiffness_N_per_m(srs, f);
  const Matrix5d Ks = fd_jacobian([&](const Eigen::Matrix<double, 5, 1>& q) {
    const Eigen::VectorXd df = k.cwiseProduct(muscle_lengths_m(*arm, data, Eigen::VectorXd(q)) - L0);
    return Eigen::Matrix<double, 5, 1>(p.R_m.transpose() * (f + df));
  }, q0);
  CHECK(rel(K.srs, Ks) < 1e-6);
  CHECK(K.srs.trace() < 0);  // restoring
  // J^T K_tool J: the tool pivot adds endpoint force K_tool (p(q) - p(q0))
  const Eigen::Vector3d p0 = endpoint_position_m(*arm, data, Eigen::VectorXd(q0));
  const Eigen::Matrix3d Kt = liao_tool_stiffness_N_per_m(f_des, l);
  const Matrix5d Ktool = fd_jacobian([&](const Eigen::Matrix<double, 5, 1>& q) {
    return Eigen::Matrix<double, 5, 1>(p.J_m.transpose() * Kt * (endpoint_position_m(*arm, data, Eigen::VectorXd(q)) - p0));
  }, q0);
  CHECK(rel(K.tool, Ktool) < 1e-6);
  // eq. (9): diag(|f|/l, |f|/l, 0) for f along z of Liao's frame
  const Eigen::Matrix3d R_TL = liao_R_TL();
  const Eigen::Matrix3d Kz = R_TL.transpose() * liao_tool_stiffness_N_per_m(R_TL * Eigen::Vector3d(0, 0, 30), 0.1) * R_TL;
  CHECK((Kz - Eigen::Vector3d(300, 300, 0).asDiagonal().toDenseMatrix()).norm() < 1e-9);
  // K_sum is symmetric (used by the smooth stability constraint)
  CHECK((K.sum() - K.sum().transpose()).norm() < 1e-6 * K.sum().norm());
  // eq. (15) against an independent computation: K_int and K_ext assembled
  // from the finite-difference Jacobians above (not from JointStiffness), the
  // eigenpairs from a symmetric solver on their sum. Each returned v must be
  // a unit eigenvector of that K for its (descending-sorted) eigenvalue, and
  // P_int = v^T K_int v, P_ext = v^T K_ext v separately. (Their sum equals the
  // eigenvalue by linearity, so checking the sum alone could not fail.)
  const StiffnessAnalysis a = analyse_stiffness(K);
  const Matrix5d Ki_fd = Ks + Km + Kg, Ke_fd = Kj + Ktool, S_fd = 0.5 * (Ki_fd + Ke_fd + (Ki_fd + Ke_fd).transpose());
  const Eigen::VectorXd lam_fd = Eigen::SelfAdjointEigenSolver<Matrix5d>(S_fd).eigenvalues().reverse();
  const double scale = S_fd.norm();
  for (int i = 0; i < 5; ++i) {
    INFO("eigenpair " << i);
    const Eigen::VectorXd v = a.eigenvectors.col(i);
    CHECK(v.norm() == Approx(1.0).epsilon(1e-12));
    CHECK(a.eigenvalues(i) == Approx(lam_fd(i)).margin(1e-5 * scale));
    CHECK((S_fd * v - a.eigenvalues(i) * v).norm() < 1e-5 * scale);
    CHECK(a.max_imag(i) < 1e-6 * scale);
    CHECK(a.P_int(i) == Approx(v.dot(Ki_fd * v)).margin(1e-5 * scale));
    CHECK(a.P_ext(i) == Approx(v.dot(Ke_fd * v)).margin(1e-5 * scale));
    if (i > 0) CHECK(a.eigenvalues(i) <= a.eigenvalues(i - 1));  // least stable first
  }
  CHECK(a.positive_count == static_cast<int>((lam_fd.array() > 0).count()));
  // the eigenvalue gap used to judge the smoothness of lambda_max
  CHECK(liao_top_eigen_gap(K) == Approx(lam_fd(0) - lam_fd(1)).margin(1e-5 * scale));
}

TEST_CASE("liao_null_space_posture_satisfies_task", "[liao]") {
  const auto arm = test_arm();
  HolzbaurData data = make_holzbaur_data(*arm);
  LiaoTask task;
  task.joint_ranges_as_bounds = false;  // the printed target (no posture inside the ranges)
  const LiaoNullSpace ns = LiaoNullSpace::tabulate(*arm, task, 30 * M_PI / 180, 60 * M_PI / 180, 7);
  REQUIRE(ns.nodes().size() == 7);
  const Eigen::Vector3d target = liao_target_in_thorax_m(task);
  CHECK((target - Eigen::Vector3d(0.27, -0.05, 0.0)).norm() < 1e-12);  // R_TL map, origin at O
  for (std::size_t k = 0; k < ns.nodes().size(); ++k) {
    const Eigen::VectorXd q = ns.node_params()[k].q;
    CHECK((endpoint_position_m(*arm, data, q) - target).norm() < 1e-9);
    CHECK(std::abs(palm_normal(*arm, data, q)(1)) < 1e-9);  // palm vertical
    CHECK(q(1) == Approx(ns.nodes()[k]).margin(1e-12));
  }
  // exact evaluation between nodes and the spline agree closely at mid-range
  const double x = 45.5 * M_PI / 180;
  const LiaoPostureParams e = liao_exact_params(*arm, data, task, ns, x);
  CHECK((e.q - ns.interpolate(x).q).norm() < 1e-2);
  // an unreachable target is reported, not tabulated
  LiaoTask far = task;
  far.p_OE_L_m = Eigen::Vector3d(0, 1.5, 0);
  CHECK_THROWS_WITH(LiaoNullSpace::tabulate(*arm, far, 0.3, 1.0, 5), Catch::Contains("out of reach"));
}

TEST_CASE("liao_null_space_is_the_lateral_elbow_branch", "[liao]") {
  // Regression: the continuation used to follow the medial half of the elbow
  // circle, whose elbow ends inside the thorax (left of the midline, behind
  // the sternum) and where eq. (4) is infeasible for q2 in 22-62 deg.
  const auto arm = test_arm();
  HolzbaurData data = make_holzbaur_data(*arm);
  LiaoTask task;
  task.joint_ranges_as_bounds = false;  // the printed target (no posture inside the ranges)
  const LiaoNullSpace ns = LiaoNullSpace::tabulate(*arm, task, 30 * M_PI / 180, 60 * M_PI / 180, 7);
  REQUIRE(ns.nodes().size() == 7);
  const Eigen::Vector3d f = liao_force_in_thorax_N(task);
  for (std::size_t k = 0; k < ns.nodes().size(); ++k) {
    const Eigen::Matrix<double, 5, 1> q = ns.node_params()[k].q;
    INFO("q2 = " << ns.nodes()[k] * 180 / M_PI << " deg, q = " << q.transpose() * 180 / M_PI);
    CHECK(liao_elbow_side_m(*arm, data, q) > 0.05);
    const Eigen::Vector3d elbow = body_pose(*arm, Eigen::VectorXd(q), "ulna").p_TB;
    CHECK(elbow.z() > 0.15);                              // right of the midline (lateral), outside the thorax
    CHECK(q(0) <= arm->range_max()[0]);                   // elv_angle within the file's range
    CHECK(q(2) > arm->range_max()[2]);                    // but shoulder_rot beyond its 20 deg (issue 23)
    CHECK(liao_force_min_residual_Nm(ns.node_params()[k], f).norm() < 1e-4);  // force control feasible
  }
  // the medial branch is still available as a choice, and its elbow is medial
  task.branch = LiaoElbowBranch::medial;
  const LiaoNullSpace nm = LiaoNullSpace::tabulate(*arm, task, 30 * M_PI / 180, 60 * M_PI / 180, 7);
  for (const auto& p : nm.node_params()) CHECK(liao_elbow_side_m(*arm, data, p.q) < -0.05);
  // where force control is infeasible the diagnostic says so (and Ipopt agrees)
  const Eigen::Matrix<double, 5, 1> r = liao_force_min_residual_Nm(nm.node_params()[0], f);
  CHECK(r.norm() > 0.5);
}

TEST_CASE("liao_in_range_null_space_keeps_every_posture_inside_the_ranges", "[liao][slow]") {
  // issue 23: the ranges are Ipopt bounds of the posture solves. The chosen
  // reading (hand 0.11 m lateral, configs/liao_push.toml): every node inside
  // the ranges and on the task; the table ends above where the posture that
  // ignores the ranges leaves shoulder_rot's 20 deg, and there the bounded
  // solve finds nothing (the Newton solve's out-of-range root is not taken).
  const auto arm = test_arm();
  HolzbaurData data = make_holzbaur_data(*arm);
  LiaoTask task;
  task.p_OE_L_m = Eigen::Vector3d(0.11, 0.27, -0.05);
  REQUIRE(task.joint_ranges_as_bounds);
  const LiaoNullSpace ns = LiaoNullSpace::tabulate(*arm, task, 0.0, M_PI / 2, 91);
  INFO("table " << ns.q2_min() * 180 / M_PI << " - " << ns.q2_max() * 180 / M_PI << " deg; " << ns.limit_low()
                << " / " << ns.limit_high());
  CHECK(ns.q2_min() * 180 / M_PI == Approx(13.0).margin(1e-9));
  CHECK(ns.q2_max() * 180 / M_PI == Approx(22.0).margin(1e-9));
  CHECK(ns.limit_high().find("shoulder_rot > 20") != std::string::npos);
  CHECK(ns.limit_low().find("out of reach") != std::string::npos);
  const Eigen::Vector3d target = liao_target_in_thorax_m(task);
  for (std::size_t k = 0; k < ns.nodes().size(); ++k) {
    const Eigen::VectorXd q = ns.node_params()[k].q;
    CHECK(liao_range_violation_rad(*arm, ns.node_params()[k].q) == 0.0);
    CHECK(ns.node_within_ranges()[k]);
    CHECK((endpoint_position_m(*arm, data, q) - target).norm() < 1e-8);
    CHECK(std::abs(palm_normal(*arm, data, q)(1)) < 1e-8);
  }
  // one node above the table: the unbounded Newton root exists but is out of range
  const double above = 23 * M_PI / 180;
  const PostureSolution u = solve_liao_posture(*arm, data, task, above, ns.node_params().back().q);
  REQUIRE(u.converged);
  CHECK(u.q(2) > arm->range_max()[2]);
  const PostureSolution b = liao_solve_posture_in_ranges(*arm, data, task, above, ns.node_params().back().q);
  CHECK_FALSE((b.converged && b.within_ranges));
  // the same task with the ranges ignored tabulates past 22 deg (out of range)
  task.joint_ranges_as_bounds = false;
  const LiaoNullSpace ni = LiaoNullSpace::tabulate(*arm, task, 0.0, M_PI / 2, 91);
  CHECK(ni.q2_max() * 180 / M_PI > 30.0);
  CHECK_FALSE(ni.node_within_ranges().back());
}

TEST_CASE("liao_task_out_of_reach_names_the_task_keys_and_the_distance", "[liao][slow]") {
  // issue 23, bad input: the printed x_des (hand at the midline) has no
  // posture inside the ranges; a ConfigError (exit 2) names the task keys and
  // says by how much it is out of reach (6.3 cm; the closest endpoint is
  // 5.4 cm lateral, with elv_angle and shoulder_rot on their upper limits).
  const auto arm = test_arm();
  LiaoTask task;
  const LiaoReach r = liao_reach_in_ranges(*arm, task);
  CHECK(r.distance_m == Approx(0.063).margin(0.002));
  CHECK(r.closest_L_m.x() == Approx(0.054).margin(0.002));
  CHECK(r.q(0) == Approx(arm->range_max()[0]).margin(1e-6));
  CHECK(r.q(2) == Approx(arm->range_max()[2]).margin(1e-6));
  LiaoTask ok = task;
  ok.p_OE_L_m.x() = 0.11;
  CHECK(liao_reach_in_ranges(*arm, ok).distance_m < 1e-6);
  LiaoStudyConfig cfg;
  cfg.arm.osim_path = holzbaur2005_default_osim_path();
  cfg.task.target_is_tool_tip = true;
  try {
    make_liao_run_context(cfg);
    FAIL("no error for a target out of reach");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("task.target_m = [0, 0.27, -0.05]") != std::string::npos);
    CHECK(m.find("task.target_is_tool_tip = true") != std::string::npos);
    CHECK(m.find("task.incisura_jugularis_in_thorax_m") != std::string::npos);
    CHECK(m.find("out of reach by 0.06") != std::string::npos);
  }
  // in reach (at one elevation) but with too short an in-range null space: also bad input
  cfg.task.target_is_tool_tip = false;
  cfg.task.p_OE_L_m.x() = 0.08;
  CHECK_THROWS_AS(make_liao_run_context(cfg), ConfigError);
  CHECK_THROWS_WITH(make_liao_run_context(cfg), Catch::Contains("task.target_m = [0.08, 0.27, -0.05]") &&
                                                    Catch::Contains("fewer than 4"));
}

TEST_CASE("liao_spline_error_covers_every_midpoint_and_quantity", "[liao]") {
  LiaoStudyConfig cfg;
  cfg.arm.osim_path = holzbaur2005_default_osim_path();
  cfg.task.joint_ranges_as_bounds = false;  // the printed target, ranges ignored (solver mechanics)
  cfg.task.q2_min_rad = 30 * M_PI / 180;
  cfg.task.q2_max_rad = 60 * M_PI / 180;
  cfg.null_space_nodes = 7;
  auto rc = make_liao_run_context(cfg);
  const std::vector<LiaoSplineError> err = liao_spline_errors(*rc);
  REQUIRE(err.size() == 10);
  // independently: the error of R and of f0m at each of the 6 midpoints; the
  // reported maximum is the largest of them, at that midpoint
  HolzbaurData data = make_holzbaur_data(*rc->arm);
  const auto& q2 = rc->null_space.nodes();
  double worst_R = 0, worst_f0m = 0, at_R = 0;
  for (std::size_t k = 0; k + 1 < q2.size(); ++k) {
    const double x = 0.5 * (q2[k] + q2[k + 1]);
    const LiaoPostureParams s = rc->null_space.interpolate(x);
    const LiaoPostureParams e = liao_exact_params(*rc->arm, data, rc->ctx.task, rc->null_space, x);
    const double eR = (s.R_m - e.R_m).norm() / e.R_m.norm();
    if (eR > worst_R) { worst_R = eR; at_R = x * 180 / M_PI; }
    worst_f0m = std::max(worst_f0m, (s.f0m_N - e.f0m_N).norm() / e.f0m_N.norm());
  }
  auto find = [&](const std::string& name) {
    for (const auto& e : err)
      if (e.quantity == name) return e;
    FAIL("no spline error for " << name);
    return LiaoSplineError{};
  };
  CHECK(find("R").max_rel_error == Approx(worst_R).epsilon(1e-9));
  CHECK(find("R").at_q2_deg == Approx(at_R).margin(1e-9));
  CHECK(find("f0m").max_rel_error == Approx(worst_f0m).epsilon(1e-9));
  for (const char* name : {"q", "dR_dq", "g", "dg_dq", "J", "dJ_dq", "V", "eq4_rhs"}) {
    INFO(name);
    CHECK(find(name).max_rel_error > 0);
    CHECK(find(name).max_rel_error < 1);
  }
}

TEST_CASE("liao_force_min_residual_matches_feasibility", "[liao]") {
  const auto arm = test_arm();
  HolzbaurData data = make_holzbaur_data(*arm);
  const LiaoPostureParams p = liao_posture_params(*arm, data, test_q());
  // feasible by construction: b = A alpha* for a box-interior alpha*
  LiaoPostureParams q = p;
  const Eigen::VectorXd a_star = Eigen::VectorXd::LinSpaced(arm->num_muscles(), 0.1, 0.7);
  q.J_m.setZero();
  q.g_Nm = p.R_m.transpose() * a_star.cwiseProduct(p.f0m_N);
  Eigen::VectorXd a;
  CHECK(liao_force_min_residual_Nm(q, Eigen::Vector3d::Zero(), &a).norm() < 1e-6);
  CHECK(a.minCoeff() >= 0.0);
  CHECK(a.maxCoeff() <= 1.0);
  // infeasible: beyond every muscle's capacity in one joint
  q.g_Nm(3) += 1e4;
  const Eigen::Matrix<double, 5, 1> r = liao_force_min_residual_Nm(q, Eigen::Vector3d::Zero());
  CHECK(r.norm() > 1e3);
  CHECK(std::abs(r(3)) > 1e3);
}

TEST_CASE("liao_controllers_satisfy_force_equality_and_stability", "[liao]") {
  LiaoStudyConfig cfg;
  cfg.arm.osim_path = holzbaur2005_default_osim_path();
  cfg.task.joint_ranges_as_bounds = false;  // the printed target, ranges ignored (solver mechanics)
  cfg.task.q2_min_rad = 0;
  cfg.task.q2_max_rad = M_PI / 2;
  cfg.null_space_nodes = 46;
  cfg.controller.stability_margin = 0.05;
  auto rc = make_liao_run_context(cfg);
  const double qg = liao_min_potential_q2(rc->ctx);
  const LiaoSolution b = solve_liao_baseline(rc->ctx, cfg.controller, qg);
  REQUIRE(b.ipopt.success);
  CHECK(b.force_residual_Nm < 1e-5);  // eq. (4) at the exact posture
  CHECK(b.alpha.minCoeff() >= -1e-8);
  CHECK(b.alpha.maxCoeff() <= 1 + 1e-8);
  CHECK(b.analysis.positive_count == 1);  // the minimal-PE baseline is unstable (paper: one positive)
  const LiaoSolution s = solve_liao_proposed(rc->ctx, cfg.controller);
  REQUIRE(s.ipopt.success);
  CHECK(s.force_residual_Nm < 1e-5);   // eq. (4) at the exact posture
  CHECK(s.analysis.positive_count == 0);
  CHECK(s.analysis.eigenvalues(0) <= -0.05 + 1e-6);  // the margin holds at the exact posture
  CHECK(s.alpha.minCoeff() >= -1e-8);
  CHECK(s.alpha.maxCoeff() <= 1 + 1e-8);
  // the polish is a small correction of the spline solution: costs within 5 %
  CHECK(s.spline_cost == Approx(s.cost).epsilon(0.05));
  // without the polish the spline optimum is reported as is, evaluated at the
  // exact posture: the spline error then shows in eq. (4) (the polish exists
  // because of it), and the polish changed the activations
  LiaoControllerSettings raw = cfg.controller;
  raw.polish_exact = false;
  const LiaoSolution u = solve_liao_proposed(rc->ctx, raw);
  REQUIRE(u.ipopt.success);
  CHECK(u.spline_status == "");
  CHECK(u.cost == Approx(s.spline_cost).epsilon(1e-9));  // the same spline solve
  CHECK(u.force_residual_Nm > 10 * s.force_residual_Nm);  // 46 nodes: 8.2e-6 vs 1.7e-7 N m
  CHECK((u.alpha - s.alpha).norm() > 1e-6);
}

namespace {
// The study as documented (configs/liao_push.toml, docs/liao_stability.md),
// without plots, timing repeats or the q2 scan (none changes a result).
LiaoStudyResult run_documented_push(const std::string& tag, std::vector<std::string> sets = {},
                                    const std::string& config = "liao_push.toml") {
  sets.insert(sets.end(), {"output.plots=false", "output.timing_repeats=0", "output.scan_step_deg=0.0"});
  const LiaoStudyConfig cfg =
      read_liao_study_config(Config::from_file(std::string(FESARM_SOURCE_DIR) + "/configs/" + config, sets));
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("fesarm_test_liao_" + tag + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(out);
  LiaoStudyResult r = run_liao_study(cfg, out);
  std::filesystem::remove_all(out);
  return r;
}
constexpr double kDegT = M_PI / 180.0;
}  // namespace

TEST_CASE("liao_study_paper_targets_regression", "[liao]") {
  // The paper's targets (issue 5) as the earlier study produced them: the
  // printed target with the ranges ignored (configs/liao_push_as_printed.toml).
  const LiaoStudyResult r = run_documented_push("targets", {}, "liao_push_as_printed.toml");
  REQUIRE(r.baseline.ipopt.success);
  REQUIRE(r.proposed.ipopt.success);
  // baseline: q2 within +-6 deg of the paper's 16 deg, exactly one positive eigenvalue
  CHECK(std::abs(r.baseline.q2_rad / kDegT - 16.0) <= 6.0);
  CHECK(r.baseline.analysis.positive_count == 1);
  // proposed: all five negative (with the margin, at the exact posture), q2 above the baseline's
  CHECK(r.proposed.analysis.positive_count == 0);
  CHECK(r.proposed.analysis.eigenvalues(0) <= -0.05 + 1e-6);
  CHECK(r.proposed.q2_rad > r.baseline.q2_rad);
  CHECK(r.proposed.force_residual_Nm < 1e-5);
  // Cost ratio. The paper's target (1.5-3x) is MISSED by this model and is
  // deliberately not asserted: along the lateral null space the cost of force
  // control falls with elevation, so the stable optimum (q2 76.6 deg since
  // issue 22's OpenSim wrap rules; 65.9 deg at the DELT2 wrap switch before)
  // is cheaper than the minimal-PE baseline (19 deg): 0.7924 / 1.3108 = 0.605
  // (docs/liao_stability.md, "Earlier result").
  // This pins that documented behaviour, so that a change in the physics (or
  // the optimiser landing elsewhere) fails here and the doc gets revisited.
  const double ratio = r.proposed.cost / r.baseline.cost;
  INFO("baseline q2 " << r.baseline.q2_rad / kDegT << " cost " << r.baseline.cost << "; proposed q2 "
                      << r.proposed.q2_rad / kDegT << " cost " << r.proposed.cost << "; ratio " << ratio);
  CHECK(ratio == Approx(0.607).margin(0.02));
  CHECK(r.baseline.cost == Approx(1.311).margin(0.01));
  CHECK(r.proposed.q2_rad / kDegT == Approx(76.6).margin(1.0));
  // lambda_max is a smooth constraint only where the top eigenvalue is simple:
  // at the optimum it is separated from the next by 0.627 N m/rad (documented)
  CHECK(r.proposed_top_eigen_gap > 0.5);
  CHECK(r.proposed_top_eigen_gap == Approx(0.627).margin(0.05));
  // spline error: measured at every midpoint for every tabulated quantity
  REQUIRE(r.spline_errors.size() == 10);
  for (const LiaoSplineError& e : r.spline_errors) {
    INFO(e.quantity << " " << e.max_rel_error << " at " << e.at_q2_deg);
    CHECK(std::isfinite(e.max_rel_error));
    CHECK(e.max_rel_error > 0);     // the spline is not exact between nodes
    CHECK(e.max_rel_error < 0.15);  // documented: the largest is dR/dq, 0.10
    CHECK(e.at_q2_deg > 19.0);
    CHECK(e.at_q2_deg < 90.0);
  }
  // 0.0391 since the issue-22 muscle paths (0.0764 before: LAT3's wrap switch
  // at 71.7 deg, which the constrained-cylinder tangent-point rule removed).
  CHECK(r.spline_max_rel_error == Approx(0.0391).margin(0.005));
}

TEST_CASE("liao_study_in_range_targets_regression", "[liao][slow]") {
  // issue 23: the documented study (configs/liao_push.toml: hand 0.11 m
  // lateral, the ranges as bounds, 21 proposed starts) against the paper's targets.
  const LiaoStudyResult r = run_documented_push("inrange");
  REQUIRE(r.baseline.ipopt.success);
  REQUIRE(r.proposed.ipopt.success);
  const double qb = r.baseline.q2_rad / kDegT, qp = r.proposed.q2_rad / kDegT;
  INFO("baseline q2 " << qb << " cost " << r.baseline.cost << "; proposed q2 " << qp << " cost " << r.proposed.cost);
  // met: baseline q2 in 16 +- 6 deg with exactly one positive eigenvalue
  CHECK(std::abs(qb - 16.0) <= 6.0);
  CHECK(r.baseline.analysis.positive_count == 1);
  // met: proposed all negative (margin, exact posture), 0 < q2 - q2_baseline <= 20 deg
  CHECK(r.proposed.analysis.positive_count == 0);
  CHECK(r.proposed.analysis.eigenvalues(0) <= -0.05 + 1e-6);
  CHECK(qp - qb > 0.0);
  CHECK(qp - qb <= 20.0);
  CHECK(r.proposed.force_residual_Nm < 1e-5);
  for (const LiaoSolution* s : {&r.baseline, &r.proposed}) {
    HolzbaurData data = make_holzbaur_data(*test_arm());
    CHECK(liao_range_violation_rad(*test_arm(), s->q) == 0.0);  // inside the file's ranges
  }
  // missed (documented, not the paper's value): along the in-range null space
  // the force-only optimum (17 deg) is already stable, so the proposed cost is
  // the force-only minimum, below the baseline's: 0.9029 / 0.9408 = 0.960
  CHECK(r.proposed.cost / r.baseline.cost == Approx(0.960).margin(0.005));
  CHECK(qp == Approx(17.0).margin(0.1));
  // multi-start: 21 starts, all succeed, one optimum
  CHECK(r.starts == 21);
  CHECK(r.starts_successful == 21);
  CHECK(r.starts_q2_max_deg - r.starts_q2_min_deg < 0.01);
  CHECK(r.starts_cost_max - r.starts_cost_min < 1e-6);
}

TEST_CASE("liao_q2_window_variant_holds_the_posture_near_the_baseline", "[liao]") {
  // Variant run push_q2_window_2deg (docs/liao_stability.md): the proposed q2
  // is bounded to the baseline's +-2 deg; the stable cost falls with q2, so
  // the optimum sits on the upper edge, at the documented 1.56x the baseline.
  // (on the printed target with the ranges ignored, configs/liao_push_as_printed.toml)
  const LiaoStudyResult r = run_documented_push("window", {"proposed.q2_window_deg=2.0"}, "liao_push_as_printed.toml");
  REQUIRE(r.baseline.ipopt.success);
  REQUIRE(r.proposed.ipopt.success);
  const double qb = r.baseline.q2_rad / kDegT, qp = r.proposed.q2_rad / kDegT;
  CHECK(qp <= qb + 2.0 + 1e-6);
  CHECK(qp >= qb - 2.0 - 1e-6);
  CHECK(qp == Approx(qb + 2.0).margin(0.05));  // on the upper edge
  CHECK(r.proposed.analysis.positive_count == 0);
  CHECK(r.proposed.analysis.eigenvalues(0) <= -0.05 + 1e-6);
  CHECK(r.proposed.force_residual_Nm < 1e-5);
  CHECK(r.proposed.cost / r.baseline.cost == Approx(1.561).margin(0.03));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[proposed]\nq2_window_deg = -1.0\n", "t.toml")),
                    Catch::Contains("proposed.q2_window_deg"));
}

TEST_CASE("liao_infeasible_task_reports_ipopt_status", "[liao]") {
  LiaoStudyConfig cfg;
  cfg.arm.osim_path = holzbaur2005_default_osim_path();
  cfg.task.joint_ranges_as_bounds = false;  // the printed target, ranges ignored (solver mechanics)
  cfg.task.f_des_L_N = Eigen::Vector3d(0, 0, 3000.0);  // far beyond the muscles
  cfg.task.q2_min_rad = 30 * M_PI / 180;
  cfg.task.q2_max_rad = 60 * M_PI / 180;
  cfg.null_space_nodes = 7;
  cfg.controller.ipopt.max_iter = 200;
  auto rc = make_liao_run_context(cfg);
  const LiaoSolution b = solve_liao_baseline(rc->ctx, cfg.controller, 45 * M_PI / 180);
  CHECK_FALSE(b.ipopt.success);
  CHECK(b.ipopt.status_name != "Solve_Succeeded");
  CHECK(b.ipopt.status_name != "Solved_To_Acceptable_Level");
  CHECK(b.force_residual_Nm > 1.0);
  INFO(b.ipopt.status_name);
  const LiaoSolution s = solve_liao_proposed(rc->ctx, cfg.controller);
  CHECK_FALSE(s.ipopt.success);
}

TEST_CASE("liao_study_records_ipopt_failures_and_goes_on", "[liao][slow]") {
  // issue 7: a failed solve is recorded with Ipopt's status, never as numbers,
  // and the study (and the map's other points) go on.
  LiaoStudyConfig cfg;
  cfg.arm.osim_path = holzbaur2005_default_osim_path();
  cfg.task.joint_ranges_as_bounds = false;  // the printed target, ranges ignored (solver mechanics)
  cfg.task.f_des_L_N = Eigen::Vector3d(0, 0, 3000.0);  // infeasible everywhere
  cfg.task.q2_min_rad = 30 * M_PI / 180;
  cfg.task.q2_max_rad = 60 * M_PI / 180;
  cfg.null_space_nodes = 7;
  cfg.controller.ipopt.max_iter = 100;
  cfg.plots = false;
  cfg.timing_repeats = 0;
  cfg.scan_step_deg = 15.0;
  cfg.proposed_starts_deg = {50.0, 35.0};
  cfg.map.enabled = true;
  cfg.map.lateral_m = {0.0};
  cfg.map.anterior_m = {0.27};
  cfg.map.vertical_m = {-0.05};
  cfg.map.force_N = {30.0, 3000.0};
  cfg.map.nodes = 7;
  cfg.map.threads = 1;
  // per process: two test runs on one machine must not share the folder
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("fesarm_test_liao_failures_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(out);
  LiaoStudyResult r;
  REQUIRE_NOTHROW(r = run_liao_study(cfg, out));
  CHECK_FALSE(r.baseline.ipopt.success);
  CHECK_FALSE(r.proposed.ipopt.success);
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string sol = slurp(out + "/solutions.csv");
  INFO(sol);
  CHECK(sol.find("baseline," + r.baseline.ipopt.status_name + ",0,") != std::string::npos);
  CHECK(sol.find("proposed," + r.proposed.ipopt.status_name + ",0,") != std::string::npos);
  CHECK(sol.find("Solve_Succeeded") == std::string::npos);
  CHECK(sol.find("nan") != std::string::npos);  // numbers of failed solves are not written as results
  const std::string eig = slurp(out + "/eigen.csv");
  CHECK(eig.find("baseline") == std::string::npos);
  const std::string starts = slurp(out + "/proposed_starts.csv");
  CHECK(std::count(starts.begin(), starts.end(), '\n') == 3);  // header + both starts
  const std::string scan = slurp(out + "/scan_q2.csv");
  CHECK(std::count(scan.begin(), scan.end(), '\n') == 4);  // 30, 45, 60 deg
  // the map: the 30 N point is solved, the 3000 N point records its status
  REQUIRE(r.map.size() == 2);
  CHECK(r.map[0].status == "ok");
  CHECK(r.map[0].baseline_status == "Solve_Succeeded");
  CHECK(r.map[0].baseline_positive >= 0);
  CHECK(r.map[1].status == "ok");
  CHECK(r.map[1].baseline_status != "Solve_Succeeded");
  CHECK(std::isnan(r.map[1].baseline_cost));
  CHECK(std::isnan(r.map[1].proposed_cost));
  CHECK_FALSE(r.map[1].proposed_status.empty());
  const std::string map = slurp(out + "/map.csv");
  CHECK(map.find(r.map[1].baseline_status) != std::string::npos);
  std::filesystem::remove_all(out);
}

TEST_CASE("liao_config_errors_name_key_and_value", "[liao]") {
  const std::string good = "[task]\ntool_length_m = 0.1\n";
  CHECK_NOTHROW(read_liao_study_config(Config::from_string(good, "t.toml")));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[task]\ntool_lenght_m = 0.1\n", "t.toml")),
                    Catch::Contains("tool_lenght_m"));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[task]\ntool_length_m = -1.0\n", "t.toml")),
                    Catch::Contains("task.tool_length_m") && Catch::Contains("-1") && Catch::Contains("t.toml"));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[stiffness]\ntendon_force_scale = \"half\"\n", "t.toml")),
                    Catch::Contains("tendon_force_scale"));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[null_space]\nbranch = \"up\"\n", "t.toml")),
                    Catch::Contains("null_space.branch") && Catch::Contains("up"));
  CHECK(read_liao_study_config(Config::from_string("[null_space]\nbranch = \"medial\"\n", "t.toml")).task.branch ==
        LiaoElbowBranch::medial);
  CHECK(read_liao_study_config(Config::from_string(good, "t.toml")).task.branch == LiaoElbowBranch::lateral);
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[task]\ntarget_m = [0.0, 0.27]\n", "t.toml")),
                    Catch::Contains("task.target_m"));
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[null_space]\nq2_min_deg = 50.0\nq2_max_deg = 40.0\n", "t.toml")),
                    Catch::Contains("q2_max_deg"));
  // the Ipopt linear solver: dense (default) or mumps, in the controllers and the posture solves alike
  CHECK_THROWS_WITH(read_liao_study_config(Config::from_string("[ipopt]\nlinear_solver = \"ma27\"\n", "t.toml")),
                    Catch::Contains("ipopt.linear_solver") && Catch::Contains("ma27") && Catch::Contains("t.toml"));
  const LiaoStudyConfig dflt = read_liao_study_config(Config::from_string(good, "t.toml"));
  CHECK(dflt.controller.ipopt.linear_solver == IpoptLinearSolver::dense);
  CHECK(dflt.task.linear_solver == IpoptLinearSolver::dense);
  const LiaoStudyConfig mumps =
      read_liao_study_config(Config::from_string("[ipopt]\nlinear_solver = \"mumps\"\n", "t.toml"));
  CHECK(mumps.controller.ipopt.linear_solver == IpoptLinearSolver::mumps);
  CHECK(mumps.task.linear_solver == IpoptLinearSolver::mumps);
}
