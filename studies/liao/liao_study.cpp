#include "studies/liao/liao_study.h"

#include "studies/liao/liao_map_message.h"
#include "studies/liao/liao_map_shard.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "engine/input_file.h"
#include "engine/atomic_file.h"
#include "optimisation/parallel.h"

namespace fesarm {
namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

LiaoStudyConfig read_liao_study_config(const Config& c) {
  LiaoStudyConfig s;
  s.arm.osim_path = c.string("arm.osim_path", holzbaur2005_default_osim_path());
  try {  // a model path that is no regular file is refused here, naming the key
    read_regular_file(s.arm.osim_path);
  } catch (const InputFileError& e) {
    c.fail("arm.osim_path", std::string("cannot read the model file: ") + e.what());
  }
  s.arm.body_mass_kg = c.number("arm.body_mass_kg", 70.0, 20.0, 200.0);
  s.arm.fes_force_scale = c.number("arm.fes_force_scale", 0.5, 0.0, 1.0, true);
  s.task.p_OE_L_m = vec3(c.numbers("task.target_m", std::vector<double>{0.0, 0.27, -0.05}, 3, -1.0, 1.0));
  s.task.f_des_L_N = vec3(c.numbers("task.force_N", std::vector<double>{0.0, 0.0, 30.0}, 3, -500.0, 500.0));
  s.task.tool_length_m = c.number("task.tool_length_m", 0.1, 0.0, 2.0, true);
  s.task.p_TO_m = vec3(c.numbers("task.incisura_jugularis_in_thorax_m", std::vector<double>{0.0, 0.0, 0.0}, 3,
                                 -0.5, 0.5));
  s.task.target_is_tool_tip = c.boolean("task.target_is_tool_tip", false);
  const double q2min = c.number("null_space.q2_min_deg", 0.0, -10.0, 180.0);
  const double q2max = c.number("null_space.q2_max_deg", 90.0, -10.0, 180.0);
  if (!(q2max > q2min)) c.fail("null_space.q2_max_deg", "must be greater than null_space.q2_min_deg");
  s.task.q2_min_rad = q2min * kDeg;
  s.task.q2_max_rad = q2max * kDeg;
  s.null_space_nodes = static_cast<int>(c.integer("null_space.nodes", 91, 4, 2000));
  s.task.branch = c.string("null_space.branch", std::string("lateral"), {"lateral", "medial"}) == "lateral"
                      ? LiaoElbowBranch::lateral
                      : LiaoElbowBranch::medial;
  s.task.joint_ranges_as_bounds =
      c.string("null_space.joint_ranges", std::string("bounds"), {"bounds", "ignored"}) == "bounds";
  s.gamma = c.number("stiffness.gamma", kCuiSrsGamma, 0.0, 1000.0, true);
  s.tendon_uses_file_F0 = c.string("stiffness.tendon_force_scale", std::string("file"), {"file", "scaled"}) == "file";
  s.controller.initial_q2_rad = c.number("proposed.initial_q2_deg", 50.0, -10.0, 180.0) * kDeg;
  s.proposed_starts_deg = c.numbers("proposed.extra_starts_deg", std::vector<double>{}, 0, -10.0, 180.0);
  s.proposed_starts_deg.insert(s.proposed_starts_deg.begin(), s.controller.initial_q2_rad / kDeg);
  s.proposed_uniform_starts = static_cast<int>(c.integer("proposed.uniform_starts", 0, 0, 1000));
  s.controller.initial_alpha = c.number("proposed.initial_alpha", 1e-4, 0.0, 1.0);
  s.controller.stability_margin = c.number("proposed.stability_margin_Nm_per_rad", 0.0, 0.0, 1e4);
  s.controller.polish_exact = c.boolean("proposed.polish_exact", true);
  s.proposed_q2_window_deg = c.number("proposed.q2_window_deg", 0.0, 0.0, 180.0);
  s.controller.ipopt.tol = c.number("ipopt.tol", 1e-8, 0.0, 1.0, true);
  s.controller.ipopt.constr_viol_tol = c.number("ipopt.constr_viol_tol", 1e-8, 0.0, 1.0, true);
  s.controller.ipopt.max_iter = static_cast<int>(c.integer("ipopt.max_iter", 500, 1, 100000));
  s.controller.ipopt.max_cpu_time_s = c.number("ipopt.max_cpu_time_s", 60.0, 0.0, 1e5, true);
  s.controller.ipopt.print_level = static_cast<int>(c.integer("ipopt.print_level", 0, 0, 12));
  parse_ipopt_linear_solver(c.string("ipopt.linear_solver", std::string("dense"), {"dense", "mumps"}),
                            s.controller.ipopt.linear_solver);
  s.task.linear_solver = s.controller.ipopt.linear_solver;
  s.map.enabled = c.boolean("map.enabled", false);
  s.map.lateral_m = c.numbers("map.lateral_m", std::vector<double>{0.0}, 0, -1.0, 1.0);
  s.map.anterior_m = c.numbers("map.anterior_m", std::vector<double>{0.27}, 0, -1.0, 1.0);
  s.map.vertical_m = c.numbers("map.vertical_m", std::vector<double>{-0.05}, 0, -1.0, 1.0);
  s.map.force_N = c.numbers("map.force_N", std::vector<double>{30.0}, 0, 0.0, 500.0);
  s.map.nodes = static_cast<int>(c.integer("map.null_space_nodes", 46, 4, 2000));
  s.map.threads = static_cast<int>(c.integer("map.threads", 2, 1, 256));
  s.plots = c.boolean("output.plots", true);
  s.scan_step_deg = c.number("output.scan_step_deg", 4.0, 0.0, 90.0);
  s.timing_repeats = static_cast<int>(c.integer("output.timing_repeats", 5, 0, 1000));
  // Bounded work and memory: a step that q2 += step cannot advance would loop
  // for ever, and the map keeps one row per grid point.
  if (s.scan_step_deg > 0.0 && s.scan_step_deg < 0.01)
    c.fail("output.scan_step_deg", "must be 0 (no scan) or >= 0.01 deg (at most 19000 scan points)");
  constexpr double kMaxMapPoints = 1.0e5;
  const double map_points = static_cast<double>(s.map.lateral_m.size()) * s.map.anterior_m.size() *
                            s.map.vertical_m.size() * s.map.force_N.size();
  if (s.map.enabled && map_points > kMaxMapPoints)
    c.fail("map.lateral_m", "the map grid (map.lateral_m x anterior_m x vertical_m x force_N) has " +
                                std::to_string(static_cast<long long>(map_points)) + " points; at most 100000");
  c.reject_unknown();
  return s;
}

std::unique_ptr<LiaoRunContext> make_liao_run_context(const LiaoStudyConfig& cfg) {
  auto rc = std::make_unique<LiaoRunContext>();
  rc->arm = HolzbaurArm::load(cfg.arm);
  if (cfg.task.joint_ranges_as_bounds) {
    // bad input (issue 23): a target the arm cannot reach inside its ranges
    rc->reach = liao_reach_in_ranges(*rc->arm, cfg.task);
    if (!(rc->reach.distance_m <= 1e-6)) throw ConfigError(liao_out_of_reach_message(cfg.task, rc->reach));
  }
  try {
    rc->null_space = LiaoNullSpace::tabulate(*rc->arm, cfg.task, cfg.task.q2_min_rad, cfg.task.q2_max_rad,
                                             cfg.null_space_nodes,
                                             cfg.task.joint_ranges_as_bounds ? &rc->reach : nullptr);
  } catch (const std::runtime_error& e) {  // the task has no (or too short a) null space: bad input, exit 2
    throw ConfigError(e.what());
  }
  rc->ctx.arm = rc->arm.get();
  rc->ctx.task = cfg.task;
  rc->ctx.null_space = &rc->null_space;
  rc->ctx.srs = liao_srs_params(*rc->arm, cfg.tendon_uses_file_F0);
  for (auto& p : rc->ctx.srs) p.gamma = cfg.gamma;
  return rc;
}

double liao_top_eigen_gap(const JointStiffness& K) {
  const Matrix5d S = K.sum();
  const Eigen::SelfAdjointEigenSolver<Matrix5d> es(0.5 * (S + S.transpose()));
  return es.eigenvalues()(4) - es.eigenvalues()(3);  // ascending
}

LiaoControllerSettings liao_proposed_settings(const LiaoStudyConfig& cfg, double baseline_q2_rad) {
  LiaoControllerSettings c = cfg.controller;
  if (cfg.proposed_q2_window_deg > 0) {
    c.q2_lower_rad = baseline_q2_rad - cfg.proposed_q2_window_deg * kDeg;
    c.q2_upper_rad = baseline_q2_rad + cfg.proposed_q2_window_deg * kDeg;
  }
  return c;
}

LiaoMapPoint liao_map_point(const LiaoStudyConfig& base, const Eigen::Vector3d& p, double force) {
  LiaoMapPoint pt;
  pt.p_OE_L_m = p;
  pt.force_N = force;
  LiaoStudyConfig cfg = base;
  cfg.task.p_OE_L_m = p;
  cfg.task.f_des_L_N = Eigen::Vector3d(0, 0, force);
  cfg.null_space_nodes = base.map.nodes;
  try {
    auto rc = make_liao_run_context(cfg);
    // an Ipopt failure is recorded with its status (never as numbers) and the other controller still runs
    const double qg = liao_min_potential_q2(rc->ctx);
    const LiaoSolution b = solve_liao_baseline(rc->ctx, cfg.controller, qg);
    const LiaoControllerSettings pc = liao_proposed_settings(cfg, qg);
    pt.baseline_status = b.ipopt.status_name;
    if (b.ipopt.success) {
      pt.baseline_q2_deg = b.q2_rad / kDeg;
      pt.baseline_cost = b.cost;
      pt.baseline_lambda_max = b.analysis.eigenvalues(0);
      pt.baseline_positive = b.analysis.positive_count;
    }
    LiaoSolution s = solve_liao_proposed(rc->ctx, pc);
    for (std::size_t i = 1; i < cfg.proposed_starts_deg.size(); ++i) {  // best successful start
      LiaoControllerSettings c = pc;
      c.initial_q2_rad = cfg.proposed_starts_deg[i] * kDeg;
      LiaoSolution t = solve_liao_proposed(rc->ctx, c);
      if (t.ipopt.success && (!s.ipopt.success || t.cost < s.cost)) s = std::move(t);
    }
    pt.proposed_status = s.ipopt.status_name;
    if (s.ipopt.success) {
      pt.proposed_q2_deg = s.q2_rad / kDeg;
      pt.proposed_cost = s.cost;
      pt.proposed_lambda_max = s.analysis.eigenvalues(0);
    }
    pt.status = "ok";
  } catch (const std::exception& e) {
    pt.status = e.what();
  }
  return pt;
}

namespace {

std::string csv_quote(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n') ch = ';';
  return s;
}

void write_solution_tables(const LiaoStudyResult& r, const LiaoRunContext& rc, const std::string& out) {
  std::ostringstream sol, act, eig;
  sol.precision(10); act.precision(10); eig.precision(10);
  sol << "controller,ipopt_status,success,iterations,q2_deg,elv_angle_deg,shoulder_elv_deg,shoulder_rot_deg,"
         "elbow_flexion_deg,pro_sup_deg,cost,force_residual_Nm,positive_eigenvalues,lambda_max,wall_time_s,"
         "spline_status,spline_cost\n";
  act << "muscle";
  eig << "controller,index,eigenvalue,imag_abs,P_int,P_ext,v0,v1,v2,v3,v4\n";
  for (const LiaoSolution* s : {&r.baseline, &r.proposed}) {
    // a failed solve is recorded with Ipopt's status; its numbers are not results (NaN)
    const bool ok = s->ipopt.success;
    auto val = [ok](double v) { return ok ? v : NAN; };
    sol << s->controller << ',' << s->ipopt.status_name << ',' << (ok ? 1 : 0) << ',' << s->ipopt.iterations << ','
        << val(s->q2_rad / kDeg);
    for (int i = 0; i < 5; ++i) sol << ',' << val(s->q(i) / kDeg);
    sol << ',' << val(s->cost) << ',' << val(s->force_residual_Nm) << ',' << (ok ? s->analysis.positive_count : -1)
        << ',' << val(s->analysis.eigenvalues(0)) << ',' << s->wall_time_s << ','
        << (s->spline_status.empty() ? "-" : s->spline_status) << ',' << s->spline_cost << '\n';
    act << ',' << s->controller;
    for (int i = 0; i < 5; ++i) {
      if (!ok) continue;
      eig << s->controller << ',' << i + 1 << ',' << s->analysis.eigenvalues(i) << ',' << s->analysis.max_imag(i)
          << ',' << s->analysis.P_int(i) << ',' << s->analysis.P_ext(i);
      for (int j = 0; j < 5; ++j) eig << ',' << s->analysis.eigenvectors(j, i);
      eig << '\n';
    }
  }
  act << '\n';
  for (int i = 0; i < rc.arm->num_muscles(); ++i)
    act << rc.arm->muscle(i).name << ',' << (r.baseline.ipopt.success ? r.baseline.alpha(i) : NAN) << ','
        << (r.proposed.ipopt.success ? r.proposed.alpha(i) : NAN) << '\n';
  write_file_atomically(out + "/solutions.csv", sol.str());
  write_file_atomically(out + "/activations.csv", act.str());
  write_file_atomically(out + "/eigen.csv", eig.str());
}

void write_null_space(const LiaoRunContext& rc, const std::string& out) {
  std::ostringstream ns;
  ns.precision(10);
  ns << "q2_deg,elv_angle_deg,shoulder_elv_deg,shoulder_rot_deg,elbow_flexion_deg,pro_sup_deg,V_J,within_ranges";
  for (const char* b : {"shoulder", "elbow", "endpoint"})
    for (const char* a : {"x", "y", "z"}) ns << ',' << b << '_' << a << "_L_m";
  ns << ",elbow_side_m\n";
  const Eigen::Matrix3d R_LT = liao_R_TL().transpose();
  const auto& nodes = rc.null_space.node_params();
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    ns << rc.null_space.nodes()[k] / kDeg;
    for (int i = 0; i < 5; ++i) ns << ',' << nodes[k].q(i) / kDeg;
    ns << ',' << nodes[k].V_J << ',' << (rc.null_space.node_within_ranges()[k] ? 1 : 0);
    const Eigen::VectorXd q = nodes[k].q;
    HolzbaurData data = make_holzbaur_data(*rc.arm);
    for (const char* body : {"humerus", "ulna", "endpoint"}) {
      Eigen::Vector3d p;
      try {
        const Eigen::Vector3d p_T = std::string(body) == "endpoint" ? endpoint_position_m(*rc.arm, data, q)
                                                                    : body_pose(*rc.arm, q, body).p_TB;
        p = R_LT * (p_T - rc.ctx.task.p_TO_m);
      } catch (const std::exception&) {
        p.setConstant(NAN);
      }
      ns << ',' << p(0) << ',' << p(1) << ',' << p(2);
    }
    ns << ',' << liao_elbow_side_m(*rc.arm, data, nodes[k].q) << '\n';
  }
  write_file_atomically(out + "/nullspace.csv", ns.str());
}

}  // namespace

std::vector<LiaoSplineError> liao_spline_errors(const LiaoRunContext& rc) {
  HolzbaurData data = make_holzbaur_data(*rc.arm);
  const Eigen::Vector3d f = liao_force_in_thorax_N(rc.ctx.task);
  std::vector<LiaoSplineError> err;
  for (const char* name : {"q", "R", "dR_dq", "f0m", "g", "dg_dq", "J", "dJ_dq", "V", "eq4_rhs"})
    err.push_back({name, 0.0, NAN});
  auto rel = [](const Eigen::MatrixXd& s, const Eigen::MatrixXd& e) {
    return (s - e).norm() / std::max(e.norm(), 1e-12);
  };
  // the derivative tables stacked over the coordinates (one quantity each)
  auto stack = [](const auto& mats) {
    Eigen::MatrixXd out(mats[0].rows(), mats[0].cols() * static_cast<int>(mats.size()));
    for (std::size_t c = 0; c < mats.size(); ++c) out.middleCols(static_cast<int>(c) * mats[0].cols(), mats[0].cols()) = mats[c];
    return out;
  };
  const auto& q2 = rc.null_space.nodes();
  for (std::size_t k = 0; k + 1 < q2.size(); ++k) {  // every interval midpoint
    const double x = 0.5 * (q2[k] + q2[k + 1]);
    const LiaoPostureParams s = rc.null_space.interpolate(x);
    const LiaoPostureParams e = liao_exact_params(*rc.arm, data, rc.ctx.task, rc.null_space, x);
    const Eigen::VectorXd bs = s.g_Nm + s.J_m.transpose() * f, be = e.g_Nm + e.J_m.transpose() * f;
    const double r[] = {rel(s.q, e.q), rel(s.R_m, e.R_m), rel(stack(s.dR_m), stack(e.dR_m)), rel(s.f0m_N, e.f0m_N),
                        rel(s.g_Nm, e.g_Nm), rel(s.dg_Nm, e.dg_Nm), rel(s.J_m, e.J_m),
                        rel(stack(s.dJ_m), stack(e.dJ_m)), std::abs(s.V_J - e.V_J) / std::max(std::abs(e.V_J), 1e-12),
                        rel(bs, be)};
    for (std::size_t i = 0; i < err.size(); ++i)
      if (r[i] > err[i].max_rel_error) {
        err[i].max_rel_error = r[i];
        err[i].at_q2_deg = x / kDeg;
      }
  }
  return err;
}

LiaoStudyResult run_liao_study(const LiaoStudyConfig& cfg, const std::string& out, BatchEvaluator* map_points) {
  std::filesystem::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();
  auto rc = make_liao_run_context(cfg);
  LiaoStudyResult r;
  r.table_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_null_space(*rc, out);
  r.spline_errors = liao_spline_errors(*rc);
  for (const LiaoSplineError& e : r.spline_errors)
    if (e.quantity == "R" || e.quantity == "eq4_rhs") r.spline_max_rel_error = std::max(r.spline_max_rel_error, e.max_rel_error);
  const double qg = liao_min_potential_q2(rc->ctx);
  r.baseline = solve_liao_baseline(rc->ctx, cfg.controller, qg);
  const LiaoControllerSettings pc = liao_proposed_settings(cfg, qg);
  r.proposed = solve_liao_proposed(rc->ctx, pc);
  std::vector<double> starts_deg = cfg.proposed_starts_deg;
  for (int i = 0; i < cfg.proposed_uniform_starts; ++i) {
    const double a = rc->null_space.q2_min(), b = rc->null_space.q2_max();
    const int n = cfg.proposed_uniform_starts;
    starts_deg.push_back((n == 1 ? 0.5 * (a + b) : a + (b - a) * i / (n - 1)) / kDeg);
  }
  {
    // further starts (local minima, paper sec. IV-A): the lowest-cost successful solve is reported
    std::ostringstream st;
    st.precision(8);
    st << "start_q2_deg,ipopt_status,q2_deg,cost,lambda_max\n";
    for (std::size_t i = 0; i < starts_deg.size(); ++i) {
      LiaoControllerSettings c = pc;
      c.initial_q2_rad = starts_deg[i] * kDeg;
      LiaoSolution s;
      try {
        s = i == 0 ? r.proposed : solve_liao_proposed(rc->ctx, c);
      } catch (const std::exception& e) {  // recorded, the other starts go on
        st << starts_deg[i] << ",error: " << csv_quote(e.what()) << ",nan,nan,nan\n";
        continue;
      }
      const bool ok = s.ipopt.success;
      ++r.starts;
      if (ok) {
        ++r.starts_successful;
        auto lo = [](double& a, double v) { a = std::isnan(a) ? v : std::min(a, v); };
        auto hi = [](double& a, double v) { a = std::isnan(a) ? v : std::max(a, v); };
        lo(r.starts_q2_min_deg, s.q2_rad / kDeg);
        hi(r.starts_q2_max_deg, s.q2_rad / kDeg);
        lo(r.starts_cost_min, s.cost);
        hi(r.starts_cost_max, s.cost);
      }
      st << starts_deg[i] << ',' << s.ipopt.status_name << ',' << (ok ? s.q2_rad / kDeg : NAN) << ','
         << (ok ? s.cost : NAN) << ',' << (ok ? s.analysis.eigenvalues(0) : NAN) << '\n';
      if (s.ipopt.success && (!r.proposed.ipopt.success || s.cost < r.proposed.cost)) r.proposed = s;
    }
    write_file_atomically(out + "/proposed_starts.csv", st.str());
  }
  std::vector<double> times;
  for (int i = 0; i < cfg.timing_repeats; ++i) times.push_back(solve_liao_proposed(rc->ctx, pc).wall_time_s);
  if (r.proposed.ipopt.success) r.proposed_top_eigen_gap = liao_top_eigen_gap(r.proposed.K);
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    r.proposed_median_time_s = times[times.size() / 2];
    r.proposed_max_time_s = times.back();
  }
  write_solution_tables(r, *rc, out);
  if (cfg.scan_step_deg > 0) {
    // Diagnostic: minimal cost with and without the stability constraint at fixed postures.
    std::ostringstream sc;
    sc.precision(8);
    sc << "q2_deg,unconstrained_status,unconstrained_cost,unconstrained_lambda_max,stable_status,stable_cost,"
          "stable_lambda_max,eq4_min_residual_Nm,eq4_min_residual_elv_angle,eq4_min_residual_shoulder_elv,"
          "eq4_min_residual_shoulder_rot,eq4_min_residual_elbow_flexion,eq4_min_residual_pro_sup\n";
    HolzbaurData data = make_holzbaur_data(*rc->arm);
    const Eigen::Vector3d f_T = liao_force_in_thorax_N(cfg.task);
    for (double q2 = rc->null_space.q2_min(); q2 <= rc->null_space.q2_max() + 1e-9; q2 += cfg.scan_step_deg * kDeg) {
      const LiaoSolution b = solve_liao_baseline(rc->ctx, cfg.controller, q2);
      LiaoControllerSettings fixed = cfg.controller;
      fixed.fix_q2 = true;
      fixed.exact_at_fixed_q2 = true;  // as the baseline: exact parameters at the posture
      fixed.initial_q2_rad = q2;
      const LiaoSolution st = solve_liao_proposed(rc->ctx, fixed);
      sc << q2 / kDeg << ',' << b.ipopt.status_name << ',' << (b.ipopt.success ? b.cost : NAN) << ','
         << (b.ipopt.success ? b.analysis.eigenvalues(0) : NAN) << ',' << st.ipopt.status_name << ','
         << (st.ipopt.success ? st.cost : NAN) << ',' << (st.ipopt.success ? st.analysis.eigenvalues(0) : NAN);
      const Eigen::Matrix<double, 5, 1> res =
          liao_force_min_residual_Nm(liao_exact_params(*rc->arm, data, rc->ctx.task, rc->null_space, q2), f_T);
      sc << ',' << res.norm();
      for (int j = 0; j < 5; ++j) sc << ',' << res(j);
      sc << '\n';
    }
    write_file_atomically(out + "/scan_q2.csv", sc.str());
  }
  if (cfg.map.enabled) {
    const std::vector<JobInput> in = liao_map_inputs(cfg);
    r.map.resize(in.size());
    if (map_points) {
      const std::vector<JobOutput> out_points = map_points->map(in);
      for (std::size_t i = 0; i < in.size(); ++i) r.map[i] = decode_liao_map_point(out_points[i]);
    } else {
      parallel_for(in.size(), cfg.map.threads, [&](std::size_t i) {
        r.map[i] = liao_map_point(cfg, Eigen::Vector3d(in[i][0], in[i][1], in[i][2]), in[i][3]);
      });
    }
    std::ostringstream m;
    m.precision(8);
    m << "x_m,y_m,z_m,force_N,status,baseline_status,baseline_q2_deg,baseline_cost,baseline_lambda_max,baseline_positive,"
         "proposed_status,proposed_q2_deg,proposed_cost,proposed_lambda_max\n";
    for (const LiaoMapPoint& p : r.map)
      m << p.p_OE_L_m(0) << ',' << p.p_OE_L_m(1) << ',' << p.p_OE_L_m(2) << ',' << p.force_N << ','
        << csv_quote(p.status) << ',' << p.baseline_status << ',' << p.baseline_q2_deg << ',' << p.baseline_cost << ','
        << p.baseline_lambda_max << ',' << p.baseline_positive << ',' << p.proposed_status << ','
        << p.proposed_q2_deg << ',' << p.proposed_cost << ',' << p.proposed_lambda_max << '\n';
    write_file_atomically(out + "/map.csv", m.str());
  }
  std::ostringstream s;
  s.precision(8);
  s << "spline_max_relative_error = " << r.spline_max_rel_error << "  # max over R and eq4_rhs, every midpoint\n";
  s << "proposed_top_eigenvalue_gap_Nm_per_rad = " << r.proposed_top_eigen_gap
    << "  # lambda_1 - lambda_2 of sym(K_sum) at the proposed optimum\n";
  if (cfg.proposed_q2_window_deg > 0) {
    s << "proposed_q2_window_deg = [" << (qg / kDeg - cfg.proposed_q2_window_deg) << ", "
      << (qg / kDeg + cfg.proposed_q2_window_deg) << "]  # variant: q2 held near the baseline's\n";
  }
  s << "proposed_starts = " << r.starts << "  # successful: " << r.starts_successful << "\n";
  s << "proposed_starts_q2_deg = [" << r.starts_q2_min_deg << ", " << r.starts_q2_max_deg
    << "]  # range of the successful starts' optima\n";
  s << "proposed_starts_cost = [" << r.starts_cost_min << ", " << r.starts_cost_max << "]\n";
  s << "null_space_table_time_s = " << r.table_time_s << "\n";
  s << "proposed_solve_time_s_median = " << r.proposed_median_time_s << "\n";
  s << "proposed_solve_time_s_max = " << r.proposed_max_time_s << "\n";
  s << "timing_repeats = " << cfg.timing_repeats << "\n";
  // which Ipopt linear solver and clock ran (the proposed controller's outcome; docs/liao_stability.md)
  s << "ipopt_linear_solver = \""
    << (r.proposed.ipopt.linear_solver.empty() ? ipopt_linear_solver_name(cfg.controller.ipopt.linear_solver)
                                               : r.proposed.ipopt.linear_solver)
    << "\"  # dense: fesarm's LDL^T through Ipopt's MA27 interface; mumps: MUMPS\n";
  s << "ipopt_clock = \"" << (r.proposed.ipopt.clock.empty() ? std::string("-") : r.proposed.ipopt.clock)
    << "\"  # coarse: fesarm's getrusage clock, 100 us; ipopt: Ipopt's own\n";
  s << "null_space_q2_deg = [" << rc->null_space.q2_min() / kDeg << ", " << rc->null_space.q2_max() / kDeg << "]\n";
  s << "null_space_joint_ranges = \"" << (cfg.task.joint_ranges_as_bounds ? "bounds" : "ignored") << "\"\n";
  s << "null_space_limit_low = \"" << rc->null_space.limit_low() << "\"  # what ends the table below\n";
  s << "null_space_limit_high = \"" << rc->null_space.limit_high() << "\"\n";
  s << "\n# spline error at every interval midpoint, per tabulated quantity:\n"
       "# max |spline - exact| / |exact| (Frobenius norms) and the q2 where it occurs\n";
  s << "[spline_error]\n";
  for (const LiaoSplineError& e : r.spline_errors)
    s << e.quantity << " = { max_relative = " << e.max_rel_error << ", at_q2_deg = " << e.at_q2_deg << " }\n";
  write_file_atomically(out + "/summary.toml", s.str());
  return r;
}

}  // namespace fesarm
