// fesarm_freeman CONFIG --out DIR [--set key=value]... [--fresh] [--design-only] [--threads N]
// Freeman et al. ILC of FES reaching in simulation: design models (Fig. 9),
// convergence criterion (Fig. 10), reference (Fig. 11), and ILC trials on the
// nonlinear Simbody plant with every design model (Fig. 12-14 data).
// SIGINT/SIGTERM: the running trial stops at its next sample (the checkpoint
// of the last finished trial stands), then the program exits with code 130; rerunning the same command resumes (a second
// signal kills at once; the checkpoints are written atomically either way).
// The independent ILC runs (design models, ellipse widths) run side by side
// on --threads threads, and under mpirun / srun over the ranks too
// (freeman_runs.h, docs/cluster.md); rank 0 alone reads the config and writes.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "engine/atomic_file.h"
#include "engine/bad_input.h"
#include "optimisation/process_group.h"
#include "engine/config_reader.h"
#include "engine/integrator.h"
#include "studies/freeman_ilc/freeman_report.h"
#include "studies/freeman_ilc/freeman_runs.h"
#include "studies/freeman_ilc/freeman_study.h"
#include "studies/freeman_ilc/ilc_run.h"
#include "studies/freeman_ilc/linearisation_check.h"
#include "studies/command_line.h"
#include "studies/exit_codes.h"
#include "studies/output_directory.h"
#include "studies/shard_option.h"
#include "studies/stop_signal.h"

using namespace fesarm;

namespace {

std::vector<DesignRow> write_design(const FreemanStudy& s, const std::string& out) {
  std::ostringstream d, bode;
  d.precision(8);
  bode.precision(8);
  d << "ratio_s,ultimate_gain,ultimate_period_s,Kp,Kd,bandwidth_Hz,peak_gain,"
       "max_mismatch_criterion,f_max_mismatch_Hz,mismatch_above_1_from_Hz,mismatch_above_1_to_Hz\n";
  std::vector<ClosedLoopModel> models;
  std::vector<DesignRow> rows;
  // eq. (23) with the design model in the adjoint and the matched model as
  // the plant: max over ω of |1 - β P(e^{jωT}) Pd*(e^{jωT})| (< 1: monotone)
  const DiscreteModel plant =
      discretise_zoh(design_closed_loop(s.design, s.matched_ratio_s()), s.ilc.sample_time_s);
  for (double r : s.ilc.design_ratios) {
    models.push_back(design_closed_loop(s.design, r));
    const ClosedLoopModel& m = models.back();
    const DiscreteModel dm = discretise_zoh(m, s.ilc.sample_time_s);
    // where it exceeds 1 (non-monotone there): the band [lo, hi] of the grid, NaN if nowhere
    double worst = 0.0, f_worst = 0.0, lo = NAN, hi = NAN;
    for (int i = 1; i <= 2000; ++i) {
      const double w = M_PI / s.ilc.sample_time_s * i / 2000.0;
      const double c = std::abs(1.0 - s.ilc.beta * evaluate(plant, w) * std::conj(evaluate(dm, w)));
      if (c > worst) worst = c, f_worst = w / (2 * M_PI);
      if (c > 1.0 + 1e-9) {
        if (std::isnan(lo)) lo = w / (2 * M_PI);
        hi = w / (2 * M_PI);
      }
    }
    rows.push_back({r, m.Kp, m.Kd, m.bandwidth_Hz, worst, lo, hi});
    d << r << ',' << m.ultimate_gain << ',' << m.ultimate_period_s << ',' << m.Kp << ',' << m.Kd << ','
      << m.bandwidth_Hz << ',' << m.peak_gain << ',' << worst << ',' << f_worst << ',' << lo << ',' << hi << '\n';
  }
  write_file_atomically(out + "/design.csv", d.str());
  bode << "f_Hz";
  for (double r : s.ilc.design_ratios) bode << ",mag_dB_" << design_ratio_label(r) << ",phase_deg_" << design_ratio_label(r);
  bode << '\n';
  for (int i = 0; i <= 400; ++i) {
    const double f = 0.01 * std::pow(1000.0, i / 400.0);
    bode << f;
    for (const ClosedLoopModel& m : models) {
      const std::complex<double> P = evaluate(m, {0.0, 2 * M_PI * f});
      bode << ',' << 20 * std::log10(std::abs(P)) << ',' << std::arg(P) * 180 / M_PI;
    }
    bode << '\n';
  }
  write_file_atomically(out + "/bode.csv", bode.str());
  // eq. (23) for the matched model
  const DiscreteModel dm = discretise_zoh(design_closed_loop(s.design, s.matched_ratio_s()), s.ilc.sample_time_s);
  std::ostringstream c;
  c.precision(8);
  c << "f_Hz";
  for (double b : s.ilc.criterion_betas) c << ",beta_" << b;
  c << '\n';
  const double nyq = 0.5 / s.ilc.sample_time_s;
  for (int i = 0; i <= 500; ++i) {
    const double f = 0.001 * std::pow(nyq / 0.001, i / 500.0);
    c << f;
    for (double b : s.ilc.criterion_betas) c << ',' << convergence_criterion(dm, b, 2 * M_PI * f);
    c << '\n';
  }
  write_file_atomically(out + "/criterion.csv", c.str());
  return rows;
}

// --merge: every shard's run folders (checkpoints, norms, trial CSVs) into
// out_dir, after checking each shard; then every run must be there.
void merge_freeman_shards(const std::vector<std::string>& dirs, const std::string& problem_text,
                          const std::vector<FreemanRun>& runs, const std::string& out_dir) {
  namespace fs = std::filesystem;
  for (const std::string& d : dirs) check_shard_folder(d, problem_text, "fesarm_freeman");
  for (const FreemanRun& run : runs) {
    std::string from;
    for (const std::string& d : dirs)
      if (fs::exists(fs::path(d) / run.folder / "checkpoint.txt")) {
        if (!from.empty())
          throw BadInput("--merge '" + d + "': run " + run.folder + " is also in '" + from + "' (a shard given twice?)");
        from = d;
      }
    if (from.empty()) throw BadInput("--merge: run " + run.folder + " is in none of the shards (a shard missing?)");
    fs::copy(fs::path(from) / run.folder, fs::path(out_dir) / run.folder,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Freeman et al. iterative learning control of FES reaching (simulation)"};
  std::string config_path, out_dir;
  std::vector<std::string> sets;
  bool fresh = false, design_only = false;
  int threads = 1;
  app.add_option("config", config_path, "TOML config (e.g. configs/freeman_ilc.toml)")->required();
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--set", sets, "override: section.key=value (TOML value)");
  app.add_flag("--fresh", fresh, "ignore existing checkpoints");
  app.add_flag("--design-only", design_only, "design models, criterion and reference only");
  app.add_option("--threads", threads, "threads per process running independent ILC runs' trials (default 1)")
      ->check(CLI::Range(1, 256));
  std::string shard_text;
  std::vector<std::string> merge_dirs;
  app.add_option("--shard", shard_text, "I/N: only the ILC runs i with i % N == I, then stop (job arrays)");
  app.add_option("--merge", merge_dirs, "shard output folders whose finished ILC runs this run takes");
  return run_command_line("fesarm_freeman", app, argc, argv, [&]() -> int {
    if (!shard_text.empty() && !merge_dirs.empty())
      throw BadInput("--shard and --merge: give one of them (a shard's task, or the merge after all shards)");
    if (fresh && !merge_dirs.empty()) throw BadInput("--merge with --fresh: the merge takes the shards' checkpoints");
    const ShardOption shard = shard_text.empty() ? ShardOption{} : parse_shard_option(shard_text);
    const std::unique_ptr<ProcessGroup> group = start_process_group();
    if (!group->is_root()) {
      // Another rank: the config as rank 0 read it, then trials until rank 0
      // is done. SIGINT/SIGTERM (mpirun forwards them) stop the running
      // trials; rank 0 then checkpoints the finished ones and releases us.
      install_stop_signal_handlers();
      const std::optional<std::string> text = group->broadcast(std::string());
      if (!text) return kExitBadInput;  // rank 0 failed first and says why
      const FreemanStudy s = read_freeman_study(Config::from_string(*text, config_path, sets));
      group->serve(freeman_trial_job(std::make_shared<const std::vector<FreemanRun>>(freeman_runs(s)),
                                     stop_signal_received),
                   threads);
      return kExitSuccess;
    }
    OutputDirectory out(out_dir, {"summary.csv", "report.md", "shard_done.txt"});  // locked; stale results gone before validation
    const Config config = Config::from_file(config_path, sets);
    const FreemanStudy s = read_freeman_study(config);
    out.create();
    group->broadcast(read_file(config_path));
    std::string problem_text;  // what the results depend on; a shard and its merge must agree
    {
      std::ostringstream t;
      t << "# effective configuration of fesarm_freeman (every default filled in)\n" << effective_config(s) << '\n';
      problem_text = t.str();
      write_file_atomically(out_dir + "/effective_config.toml", problem_text);
    }
    FreemanResults results;
    results.design = write_design(s, out_dir);
    const FreemanContext ctx(s);
    {
      std::ostringstream r;
      r.precision(10);
      r << "time_s,x_m,y_m,thu_rad,thf_rad,beta_rad\n";
      for (int k = 0; k <= ctx.reference.N; ++k)
        r << ctx.reference.t_s[k] << ',' << ctx.reference.x(k, 0) << ',' << ctx.reference.x(k, 1) << ','
          << ctx.reference.q(k, 0) << ',' << ctx.reference.q(k, 1) << ','
          << std::acos(-std::cos(ctx.reference.q(k, 1)) * std::cos(s.arm.gamma_rad)) << '\n';
      write_file_atomically(out_dir + "/reference.csv", r.str());
    }
    std::cout << "matched ratio (b3 + K_M2)/K_B2 = " << s.matched_ratio_s() << " s; feedback Kp = "
              << ctx.feedback.Kp << " N m/rad, Kd = " << ctx.feedback.Kd << " N m s/rad, bandwidth "
              << ctx.feedback.bandwidth_Hz << " Hz\n";
    // Fig. 7: the linearising controller on the full plant vs G(s), open-loop w
    write_file_atomically(out_dir + "/linearisation.csv",
                          linearisation_csv(linearisation_check(ctx, reference_tracking_w(ctx))));
    if (design_only) return 0;
    install_stop_signal_handlers();
    const auto runs = std::make_shared<const std::vector<FreemanRun>>(freeman_runs(s));
    std::vector<std::size_t> which;  // the runs of this command: all, or this shard's
    for (std::size_t i = 0; i < runs->size(); ++i)
      if (shard.takes(i)) which.push_back(i);
    if (!merge_dirs.empty()) merge_freeman_shards(merge_dirs, problem_text, *runs, out_dir);
    const std::unique_ptr<BatchEvaluator> trials =
        group->evaluator(freeman_trial_job(runs, stop_signal_received), threads);
    const FreemanRunsOutcome done = run_freeman_runs(*runs, out_dir, fresh, *trials, stop_signal_received, which);
    if (!done.finished) {
      for (std::size_t k = 0; k < which.size(); ++k)
        if (done.runs[k].next_trial < (*runs)[which[k]].trials())
          std::fprintf(stderr, "fesarm_freeman: interrupted: %s at trial %d of %d\n", (*runs)[which[k]].folder.c_str(),
                     done.runs[k].next_trial, (*runs)[which[k]].trials());
      std::fprintf(stderr, "fesarm_freeman: checkpoints written; re-run the same command to resume\n");
      return kExitInterrupted;
    }
    if (!shard_text.empty()) {
      mark_shard_done(out_dir, problem_text, shard);
      std::printf("shard %d/%d: %zu of %zu ILC runs finished in %s\n", shard.index, shard.count, which.size(),
                  runs->size(), out_dir.c_str());
      return kExitSuccess;
    }
    std::ostringstream summary;
    summary << "design_ratio_s,bandwidth_Hz";
    for (int k = 1; k <= s.ilc.trials; ++k) summary << ",trial_" << k << "_mm";
    summary << '\n';
    std::ostringstream ellipse;
    ellipse.precision(8);
    ellipse << "semi_minor_m";
    for (int k = 1; k <= s.ellipse_sensitivity.trials; ++k) ellipse << ",trial_" << k << "_mm";
    ellipse << '\n';
    for (std::size_t i = 0; i < runs->size(); ++i) {
      const FreemanRun& run = (*runs)[i];
      const IlcCheckpoint& c = done.runs[i];
      if (run.kind == FreemanRun::Kind::design_model) {
        const double bandwidth_Hz = design_closed_loop(s.design, run.value).bandwidth_Hz;
        results.runs.push_back({run.value, c.rms_hand_error_mm});
        summary << run.value << ',' << bandwidth_Hz;
        for (double e : c.rms_hand_error_mm) summary << ',' << e;
        summary << '\n';
        std::cout << "design " << design_ratio_label(run.value) << " (bandwidth " << bandwidth_Hz
                  << " Hz): error norm (mm)";
      } else {
        results.ellipse.push_back({run.value, c.rms_hand_error_mm});
        ellipse << run.value;
        for (double e : c.rms_hand_error_mm) ellipse << ',' << e;
        ellipse << '\n';
        std::cout << "ellipse half-width " << run.value << " m: error norm (mm)";
      }
      for (double e : c.rms_hand_error_mm) std::printf(" %.2f", e);
      std::cout << std::endl;
    }
    write_file_atomically(out_dir + "/summary.csv", summary.str());
    if (s.ellipse_sensitivity.trials > 0) write_file_atomically(out_dir + "/ellipse_sensitivity.csv", ellipse.str());
    // the command as given, the output directory named as such (so that a
    // resumed run into another directory writes the same report), without
    // --threads and --merge (the results do not depend on them)
    std::string command = "fesarm_freeman";
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--threads" && i + 1 < argc) {
        ++i;
      } else if (a == "--merge") {  // nor where the runs were computed
        while (i + 1 < argc && std::string(argv[i + 1]).rfind("-", 0) != 0) ++i;
      } else if (a.rfind("--threads=", 0) == 0 || a.rfind("--merge=", 0) == 0) {
      } else if (a == "--out" && i + 1 < argc) {
        command += " --out <this directory>";
        ++i;
      } else {
        command += " " + (a.rfind("--out=", 0) == 0 ? std::string("--out=<this directory>") : a);
      }
    }
    write_file_atomically(out_dir + "/report.md", freeman_report_markdown(s, results, command));
    std::cout << "report: " << out_dir << "/report.md\n";
    return 0;
  });
}
