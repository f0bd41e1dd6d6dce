// fesarm_liao CONFIG --out DIR [--set key=value]... [--shard I/N | --merge DIR...]
// Liao et al. stability-constrained FES force control ("pushing with a
// stick") on the Holzbaur arm: baseline and proposed controllers, K_sum
// eigenvalues and projections, optional stability map, figures.
// --shard I/N: only the map points i % N == I into DIR (a job array's task);
// --merge DIR...: the whole study with the map taken from those shards
// (liao_map_shard.h, docs/cluster.md).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "engine/atomic_file.h"
#include "optimisation/process_group.h"
#include "studies/command_line.h"
#include "studies/exit_codes.h"
#include "studies/output_directory.h"
#include "engine/bad_input.h"
#include "studies/liao/liao_map_message.h"
#include "studies/liao/liao_map_shard.h"
#include "studies/liao/liao_study.h"

namespace {

void print_solution(const fesarm::LiaoSolution& s) {
  if (!s.ipopt.success) {
    std::printf("%-9s ipopt=%s iter=%d: FAILED (no result)\n", s.controller.c_str(), s.ipopt.status_name.c_str(),
                s.ipopt.iterations);
    return;
  }
  std::printf("%-9s ipopt=%s iter=%d q2=%.2f deg cost=%.4f |eq4|=%.2e N m, %.3f s\n", s.controller.c_str(),
              s.ipopt.status_name.c_str(), s.ipopt.iterations, s.q2_rad * 180 / M_PI, s.cost, s.force_residual_Nm,
              s.wall_time_s);
  std::printf("          eig(K_sum) =");
  for (int i = 0; i < 5; ++i) std::printf(" %.3f", s.analysis.eigenvalues(i));
  std::printf("  (positive: %d)\n", s.analysis.positive_count);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Liao et al. stability-constrained FES force control (pushing with a stick)"};
  std::string config_path, out_dir;
  std::vector<std::string> sets;
  app.add_option("config", config_path, "TOML config")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--set", sets, "override key=value (TOML value)");
  std::string shard_text;
  std::vector<std::string> merge_dirs;
  app.add_option("--shard", shard_text, "I/N: only the stability-map points i with i % N == I, then stop (job arrays)");
  app.add_option("--merge", merge_dirs, "shard output folders whose map points this run takes");
  return fesarm::run_command_line("fesarm_liao", app, argc, argv, [&]() -> int {
    // Under mpirun / srun the stability map's points are spread over the
    // ranks (docs/cluster.md); rank 0 does everything else and alone writes.
    const std::unique_ptr<fesarm::ProcessGroup> group = fesarm::start_process_group();
    if (!shard_text.empty() && !merge_dirs.empty())
      throw fesarm::BadInput("--shard and --merge: give one of them (a shard's task, or the merge after all shards)");
    const fesarm::ShardOption shard = shard_text.empty() ? fesarm::ShardOption{} : fesarm::parse_shard_option(shard_text);
    if (!group->is_root()) {
      const std::optional<std::string> text = group->broadcast(std::string());
      if (!text) return fesarm::kExitBadInput;  // rank 0 failed first and says why
      const fesarm::LiaoStudyConfig cfg =
          fesarm::read_liao_study_config(fesarm::Config::from_string(*text, config_path, sets));
      group->serve(fesarm::liao_map_job(cfg), cfg.map.threads);
      return fesarm::kExitSuccess;
    }
    if (!shard_text.empty()) {  // a job array's task: this shard's map points only
      fesarm::OutputDirectory out(out_dir, {"map_shard.txt", "shard_done.txt", "problem.toml"});
      const fesarm::Config config = fesarm::Config::from_file(config_path, sets);
      const fesarm::LiaoStudyConfig cfg = fesarm::read_liao_study_config(config);
      if (!cfg.map.enabled)
        throw fesarm::BadInput("--shard " + shard_text + ": the config has no stability map to split (map.enabled = false)");
      out.create();
      group->broadcast(fesarm::read_file(config_path));
      const auto map_points = group->evaluator(fesarm::liao_map_job(cfg), cfg.map.threads);
      const std::size_t n = fesarm::run_liao_map_shard(cfg, shard, *map_points, out_dir,
                                                       fesarm::liao_map_problem_text(config));
      std::printf("shard %d/%d: %zu of %zu map points in %s/map_shard.txt\n", shard.index, shard.count, n,
                  fesarm::liao_map_inputs(cfg).size(), out_dir.c_str());
      return fesarm::kExitSuccess;
    }
    fesarm::OutputDirectory out(out_dir, {"summary.toml", "command.txt", "effective_config.toml", "solutions.csv",
                                          "activations.csv", "eigen.csv", "nullspace.csv", "proposed_starts.csv",
                                          "scan_q2.csv", "map.csv"});
    const fesarm::Config config = fesarm::Config::from_file(config_path, sets);
    const fesarm::LiaoStudyConfig cfg = fesarm::read_liao_study_config(config);
    std::unique_ptr<fesarm::BatchEvaluator> merged;
    if (!merge_dirs.empty()) {
      if (!cfg.map.enabled) throw fesarm::BadInput("--merge: the config has no stability map (map.enabled = false)");
      merged = fesarm::merged_liao_map(cfg, merge_dirs, fesarm::liao_map_problem_text(config));
    }
    out.create();
    group->broadcast(fesarm::read_file(config_path));
    const auto map_points = group->evaluator(fesarm::liao_map_job(cfg), cfg.map.threads);
    fesarm::BatchEvaluator* const map_source = merged ? merged.get() : group->size() > 1 ? map_points.get() : nullptr;
    const fesarm::LiaoStudyResult r = fesarm::run_liao_study(cfg, out_dir, map_source);
    std::string cmd = "fesarm_liao " + config_path + " --out " + out_dir;
    for (const auto& s : sets) cmd += " --set " + s;
    for (const auto& d : merge_dirs) cmd += " --merge " + d;
    fesarm::write_file_atomically(out_dir + "/command.txt", cmd + "\n");
    std::ostringstream eff;
    eff << config.table() << "\n";
    fesarm::write_file_atomically(out_dir + "/effective_config.toml", eff.str());
    print_solution(r.baseline);
    print_solution(r.proposed);
    std::printf("null-space table %.3f s; proposed solve median %.3f s, max %.3f s\n", r.table_time_s,
                r.proposed_median_time_s, r.proposed_max_time_s);
    std::printf("spline max relative error at every midpoint (eq. 4 rhs, R): %.2e; per quantity:", r.spline_max_rel_error);
    for (const auto& e : r.spline_errors) std::printf(" %s %.2e", e.quantity.c_str(), e.max_rel_error);
    std::printf("\nproposed: lambda_1 - lambda_2 of sym(K_sum) = %.4g N m/rad\n", r.proposed_top_eigen_gap);
    int rc = 0;
    for (const fesarm::LiaoSolution* s : {&r.baseline, &r.proposed})
      if (!s->ipopt.success) {
        std::fprintf(stderr, "fesarm_liao: %s controller FAILED: Ipopt status %s (%d); its numbers are not a result\n",
                     s->controller.c_str(), s->ipopt.status_name.c_str(), s->ipopt.status);
        rc = fesarm::kExitSolverFailed;
      }
    if (cfg.plots) {
      const std::string cmdline = std::string("/usr/bin/python3 ") + FESARM_LIAO_SCRIPT + " " + out_dir;
      if (std::system(cmdline.c_str()) != 0) std::fprintf(stderr, "fesarm_liao: plotting failed\n");
    }
    return rc;
  });
}
