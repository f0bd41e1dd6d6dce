#pragma once
// Config-driven Liao stability study: reads a strict TOML config, builds the
// arm, the null space, runs the baseline and proposed controllers (and the
// optional stability map), writes CSV tables to an output directory.
#include <string>
#include <vector>

#include "engine/config_reader.h"
#include "studies/liao/liao_controllers.h"

namespace fesarm {

struct LiaoMapSettings {
  bool enabled = false;
  std::vector<double> lateral_m, anterior_m, vertical_m;  // endpoint grid in L (origin O)
  std::vector<double> force_N;                            // |f_des| along +z
  int nodes = 46;
  int threads = 2;
};

struct LiaoStudyConfig {
  HolzbaurArmOptions arm;
  LiaoTask task;
  int null_space_nodes = 91;
  double gamma = kCuiSrsGamma;
  bool tendon_uses_file_F0 = true;
  LiaoControllerSettings controller;
  std::vector<double> proposed_starts_deg{50.0};  // best successful start is reported
  LiaoMapSettings map;
  bool plots = true;
  int timing_repeats = 5;
  double scan_step_deg = 4.0;  // cost of stability vs q2 (0: off)  // proposed solves timed (median reported)
};

// Throws ConfigError naming file/key/value; rejects unknown keys.
LiaoStudyConfig read_liao_study_config(const Config& config);

struct LiaoMapPoint {
  Eigen::Vector3d p_OE_L_m;
  double force_N = 0;
  std::string status;           // "ok" or why not (exception text)
  std::string baseline_status;  // Ipopt status of the baseline solve
  double baseline_q2_deg = NAN, baseline_cost = NAN, baseline_lambda_max = NAN;
  int baseline_positive = -1;
  double proposed_q2_deg = NAN, proposed_cost = NAN, proposed_lambda_max = NAN;
  std::string proposed_status;  // Ipopt status of the best proposed start
};

struct LiaoStudyResult {
  LiaoSolution baseline, proposed;
  double spline_max_rel_error = 0;  // over midpoints, eq. (4) terms
  double proposed_median_time_s = 0, proposed_max_time_s = 0;
  double table_time_s = 0;          // null-space tabulation
  std::vector<LiaoMapPoint> map;
};

struct LiaoRunContext {
  std::shared_ptr<const HolzbaurArm> arm;
  LiaoNullSpace null_space;
  LiaoContext ctx;
};
std::unique_ptr<LiaoRunContext> make_liao_run_context(const LiaoStudyConfig& cfg);

// Runs everything and writes DIR/{nullspace,solutions,activations,eigen,map}.csv.
LiaoStudyResult run_liao_study(const LiaoStudyConfig& cfg, const std::string& out_dir);

LiaoMapPoint liao_map_point(const LiaoStudyConfig& cfg, const Eigen::Vector3d& p_OE_L_m, double force_N);

}  // namespace fesarm
