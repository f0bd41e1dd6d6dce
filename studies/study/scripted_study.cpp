#include "studies/study/scripted_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "engine/atomic_file.h"
#include "studies/output_directory.h"
#include "studies/plot_script.h"
#include "studies/jagodnik2010/trial_message.h"
#include "studies/problem_file.h"
#include "studies/stop_signal.h"
#include "studies/study/seed_agreement.h"
#include "studies/study/study_optimisation.h"
#include "studies/study/study_ranks.h"
#include "studies/version.h"

namespace fesarm {

namespace fs = std::filesystem;

namespace {

std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

// Everything that changes a cost: the effective config without the
// optimiser's stop rules, threads, tests and report.
std::string problem_definition(const StudyConfig& cfg) {
  toml::table t = cfg.effective;
  for (const char* k : {"study", "tests", "test_tasks", "sa", "cmaes", "reference"}) t.erase(k);
  if (auto* o = t["optimiser"].as_table()) {
    o->erase("seeds");
    o->erase("threads");
  }
  if (auto* ks = t["controllers"].as_table())
    for (auto&& [name, k] : *ks)
      if (auto* kt = k.as_table()) {
        kt->erase("seeds");
        kt->erase("max_evaluations");
      }
  std::ostringstream s;
  s << "# the problem these checkpoints belong to; resuming requires the same\n" << t << "\n";
  return s.str();
}

std::string terms_header() {
  std::string h;
  for (const char* t : kCostTermNames) h += std::string(",") + t;
  return h;
}
std::string terms_row(const std::map<std::string, double>& terms) {
  std::string r;
  for (const char* t : kCostTermNames) r += "," + exact(terms.at(t));
  return r;
}

// [reference]: each value beside the study's (reference.csv and a report
// section; with study.reference_tolerance_percent, met or missed). "" if none.
std::string reference_table(const StudyConfig& cfg, const std::map<std::string, double>& results, const fs::path& out) {
  if (cfg.references.empty()) return "";
  std::string csv = "controller,test,quantity,reference,study,difference_percent";
  const bool judged = cfg.reference_tolerance_percent > 0.0;
  csv += judged ? ",met\n" : "\n";
  std::string md = "## Reference values\n\n| controller | test | quantity | reference | study | difference |" +
                   std::string(judged ? " within ±" + num(cfg.reference_tolerance_percent, 1) + " % |" : "") +
                   "\n|---|---|---|---|---|---|" + (judged ? "---|" : "") + "\n";
  for (const StudyReference& r : cfg.references) {
    const double v = results.at(r.controller + "," + r.test + "," + r.quantity);
    const double d = r.value != 0.0 ? 100.0 * (v - r.value) / r.value : std::nan("");
    const bool met = std::isfinite(d) ? std::fabs(d) <= cfg.reference_tolerance_percent : v == r.value;
    csv += r.controller + "," + r.test + "," + r.quantity + "," + exact(r.value) + "," + exact(v) + "," + exact(d) +
           (judged ? std::string(",") + (met ? "true" : "false") : "") + "\n";
    md += "| " + r.controller + " | " + r.test + " | " + r.quantity + " | " + num(r.value, 3) + " | " + num(v, 3) +
          " | " + num(d, 1) + " % |" + (judged ? std::string(met ? " **met** |" : " **missed** |") : "") + "\n";
  }
  write_file_atomically((out / "reference.csv").string(), csv);
  return md + "\n";
}

}  // namespace

int run_study(const std::string& config_path, const std::string& out_dir, const std::vector<std::string>& overrides,
              const std::string& command_line) {
  // Under mpirun / srun: rank 0 runs the study, the others its movements.
  const std::unique_ptr<ProcessGroup> group = start_process_group();
  if (!group->is_root()) return serve_study_movements(*group, config_path, overrides, read_study_config);
  const auto wall0 = std::chrono::steady_clock::now();
  OutputDirectory out_directory(out_dir, {"report.md"});  // locked before the config is read
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  const Config config = Config::from_file(config_path, overrides);
  StudyConfig cfg = read_study_config(config, registry);
  cfg.trial.simulation.stop_requested = stop_signal_received;  // honoured inside a movement
  // Every test's arm, built before anything is written (a refusal names the test).
  for (const StudyTest& t : cfg.tests) {
    try {
      prepare_arm(cfg.arm, t.perturbation, t.tasks.size());
    } catch (const std::exception& e) {
      config.fail("tests." + t.name + ".mass_scale", std::string("the perturbed arm cannot be built: ") + e.what());
    }
  }
  const fs::path out(out_dir);
  out_directory.create();
  {
    std::ostringstream eff;
    eff << "# effective configuration of `fesarm study` (every default filled in); re-run with\n"
        << "#   fesarm study effective_config.toml --out DIR\n"
        << cfg.effective << "\n";
    write_file_atomically((out / "effective_config.toml").string(), eff.str());
  }
  require_same_problem(out / "problem.toml", problem_definition(cfg));
  install_stop_signal_handlers();
  // The other ranks parse the very text rank 0 read.
  group->broadcast(read_file(config_path));
  const StudyJobs jobs(cfg, registry);
  const std::unique_ptr<BatchEvaluator> evaluator = group->evaluator(std::cref(jobs), cfg.threads, trial_request_kind);
  if (group->size() > 1)
    std::fprintf(stderr, "== %s, %d threads each: movements spread over %d workers\n", group->description().c_str(),
                 cfg.threads, evaluator->workers());

  // 1. Optimisation, every controller and seed (each its own run: study_optimisation.h).
  std::vector<OptimisationRun> runs;
  for (const StudyController& k : cfg.controllers) {
    const std::string method = k.method.empty() ? cfg.optimiser : k.method;
    const std::vector<std::uint64_t> seeds = method == "none" ? std::vector<std::uint64_t>{0}
                                             : k.seeds.empty() ? cfg.seeds : k.seeds;
    for (std::uint64_t seed : seeds) {
      runs.push_back(run_optimisation(controller_run(cfg, k, seed, runs, out_dir, evaluator->workers()), *evaluator,
                                      jobs, cfg.reading));
      if (runs.back().interrupted) {
        std::fprintf(stderr, "interrupted: checkpoint written; re-run the same command to resume\n");
        return 130;
      }
    }
  }
  std::string runs_csv = "controller,layout,optimiser,seed,cost,evaluations,session_evaluations,resumed,stop_reason,session_wall_s,parameters\n";
  for (const OptimisationRun& r : runs) {
    const StudyController* k = nullptr;
    for (const auto& c : cfg.controllers)
      if (c.name == r.controller) k = &c;
    runs_csv += r.controller + "," + k->layout_name + "," + r.method + "," + std::to_string(r.seed) + "," +
                exact(r.cost) + "," + std::to_string(r.evaluations) + "," + std::to_string(r.session_evaluations) +
                "," + (r.resumed ? "true" : "false") + "," + r.stop_reason + "," + num(r.wall_s, 1) + ",";
    for (Eigen::Index i = 0; i < r.parameters.size(); ++i) runs_csv += (i ? " " : "") + exact(r.parameters[i]);
    runs_csv += "\n";
  }
  write_file_atomically((out / "optimisation_runs.csv").string(), runs_csv);
  std::vector<OptimisationRun> best;
  for (const StudyController& k : cfg.controllers) best.push_back(*best_run(runs, k.name));
  {  // every run against the best run of its controller (Jagodnik 2010 §2.3.1)
    std::vector<SeedRun> seed_runs;
    for (const OptimisationRun& r : runs) seed_runs.push_back({r.controller, r.seed, r.cost, r.gains});
    write_file_atomically((out / "seed_agreement.csv").string(), seed_agreement_table(seed_agreement(seed_runs)));
  }
  // 2. The best controllers on the training tasks (Jagodnik's Table 3).
  std::string results = "controller,test,quantity,value\n";
  std::map<std::string, double> by_key;  // "controller,test,quantity"
  auto result = [&results, &by_key](const std::string& k, const std::string& t, const std::string& q, double v) {
    results += k + "," + t + "," + q + "," + exact(v) + "\n";
    by_key[k + "," + t + "," + q] = v;
  };
  std::string t3csv = "controller,cost" + terms_header() + "\n";
  std::string t3md = "| controller | parameters | cost |";
  for (const char* t : kCostTermNames) t3md += std::string(" ") + t + " |";
  t3md += "\n|---|---|---|";
  for (std::size_t i = 0; i < kCostTermNames.size(); ++i) t3md += "---|";
  t3md += "\n";
  std::string gains_csv = "controller,muscle";
  for (int b = 0; b < 3; ++b)
    for (const auto& q : cfg.arm.coordinate_names) gains_csv += "," + std::string(b == 0 ? "G_" : (b == 1 ? "G_d" : "G_i")) + q;
  gains_csv += "\n";
  for (std::size_t i = 0; i < best.size(); ++i) {
    const OptimisationRun& b = best[i];
    const StudyController& k = cfg.controllers[i];
    const auto trials = run_study_jobs(*evaluator, jobs, 0, {b.gains})[0];
    const double cost = weighted_cost(trials, cfg.weights, cfg.reading);
    const auto terms = cost_terms(trials, cfg.reading);
    t3csv += b.controller + "," + exact(cost) + terms_row(terms) + "\n";
    result(b.controller, "training", "cost", cost);
    result(b.controller, "training", "error_deg", terms.at("error_deg"));
    result(b.controller, "training", "effort_N", terms.at("effort_N"));
    std::string params;
    for (int p = 0; p < k.layout.dimension(); ++p)
      params += (p ? ", " : "") + k.layout.parameters[static_cast<std::size_t>(p)] + " = " + num(b.parameters[p], 4);
    if (k.layout.dimension() > 6) params = std::to_string(k.layout.dimension()) + " (optimisation_runs.csv)";
    t3md += "| " + b.controller + " | " + params + " | " + num(cost, 4) + " |";
    for (const char* t : kCostTermNames) t3md += " " + num(terms.at(t), 4) + " |";
    t3md += "\n";
    for (Eigen::Index m = 0; m < b.gains.rows(); ++m) {
      gains_csv += b.controller + "," + cfg.arm.muscle_names[static_cast<std::size_t>(m)];
      for (Eigen::Index c = 0; c < b.gains.cols(); ++c) gains_csv += "," + exact(b.gains(m, c));
      gains_csv += "\n";
    }
  }
  write_file_atomically((out / "training.csv").string(), t3csv);
  write_file_atomically((out / "gains.csv").string(), gains_csv);

  // 3. Tests (Jagodnik's Table 4), every controller.
  std::string t4csv = "controller,test,trials,failed,integration_failures,mean_error_deg,mean_ss_error_deg,mean_effort_N" +
                      terms_header() + "\n";
  std::string t4md = "| controller | test | tasks | mean error ° | mean SS error ° | mean effort N | failed | final error ° | peak activation | time in band |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto tests_start = std::chrono::steady_clock::now();
  const std::size_t total = best.size() * cfg.tests.size();
  std::size_t done = 0;
  for (const OptimisationRun& b : best)
    for (std::size_t ti = 0; ti < cfg.tests.size(); ++ti) {
      const StudyTest& test = cfg.tests[ti];
      const auto trials = run_study_jobs(*evaluator, jobs, static_cast<int>(ti) + 1, {b.gains})[0];
      std::vector<TrialOutcome> outcomes;
      for (const auto& t : trials) outcomes.push_back(t.outcome);
      const TestSummary s = summarise(outcomes, cfg.reading);
      const auto terms = cost_terms(trials, cfg.reading);
      t4csv += b.controller + "," + test.name + "," + std::to_string(s.trials) + "," + std::to_string(s.failed) + "," +
               std::to_string(s.integration_failures) + "," + exact(s.mean_error_deg) + "," + exact(s.mean_ss_error_deg) +
               "," + exact(s.mean_effort_N) + terms_row(terms) + "\n";
      t4md += "| " + b.controller + " | " + test.name + " | " + std::to_string(s.trials) + " | " + num(s.mean_error_deg, 2) +
              " | " + num(s.mean_ss_error_deg, 2) + " | " + num(s.mean_effort_N, 2) + " | " + std::to_string(s.failed) +
              (s.integration_failures ? " (" + std::to_string(s.integration_failures) + " integrator failures)" : "") +
              " | " + num(terms.at("final_error_deg"), 2) + " | " + num(terms.at("peak_activation"), 3) + " | " +
              num(terms.at("time_in_band"), 3) + " |\n";
      result(b.controller, test.name, "mean_error_deg", s.mean_error_deg);
      result(b.controller, test.name, "mean_ss_error_deg", s.mean_ss_error_deg);
      result(b.controller, test.name, "mean_effort_N", s.mean_effort_N);
      result(b.controller, test.name, "failed", s.failed);
      ++done;
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tests_start).count();
      std::printf("[tests] controller %s, %s: %d trials, %d failed (%zu of %zu, %.0f s, ETA %s)\n", b.controller.c_str(),
                  test.name.c_str(), s.trials, s.failed, done, total, elapsed_s,
                  format_duration_s(elapsed_s / static_cast<double>(done) * static_cast<double>(total - done)).c_str());
      std::fflush(stdout);
    }
  write_file_atomically((out / "tests.csv").string(), t4csv);
  write_file_atomically((out / "results_exact.csv").string(), results);
  const std::string reference_md = reference_table(cfg, by_key, out);

  // 4. Time series and figures.
  for (const OptimisationRun& b : best)
    record_study_movement(cfg.arm, jobs.arm(0), registry, b.gains, cfg.training.front(), cfg.trial,
                          (out / ("movement_" + b.controller + ".csv")).string());
  std::string figures_note;
  if (cfg.make_figures) figures_note = run_plot_script("studies/study/plot_study.py", out.string());

  // 5. Report.
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::ostringstream rep;
  rep << "# fesarm study\n\nGenerated by `" << command_line << "` (fesarm " << kVersion << "), config `" << config_path
      << "`, wall time " << num(wall / 60.0, 1) << " min this session. Arm " << cfg.arm.model << " (" << cfg.arm.dofs
      << " coordinates, " << cfg.arm.muscles << " muscles), " << cfg.training.size() << " training tasks of "
      << num(cfg.trial.simulation.duration_s, 2) << " s; optimiser " << cfg.optimiser;
  if (cfg.optimiser != "none") {
    rep << ", seeds";
    for (auto s : cfg.seeds) rep << ' ' << s;
  }
  rep << ". Cost f =";
  bool first = true;
  for (const char* t : kCostTermNames)
    if (cfg.weights.count(t)) {
      rep << (first ? " " : " + ") << cfg.weights.at(t) << " · " << t;
      first = false;
    }
  rep << " (docs/study.md).\n\n## Training tasks (best run of each controller)\n\n" << t3md
      << "\nEvery run: `optimisation_runs.csv`; gains: `gains.csv`; full precision: `training.csv`, `results_exact.csv`.\n\n"
      << "## Tests\n\n"
      << (cfg.tests.empty() ? std::string("(none)\n") : t4md)
      << "\nMean error and effort are means over the trials of eq. (5)/(6); SS error is the mean over successful trials; "
         "the last three columns are the cost terms final_error_deg, peak_activation and time_in_band (`tests.csv`).\n\n"
      << reference_md << "## Figures\n\n![movements](movements.png)\n\n![tests](tests.png)\n" << figures_note;
  write_file_atomically((out / "report.md").string(), rep.str());
  std::printf("%s\n%s\nreport: %s\n", t3md.c_str(), t4md.c_str(), (out / "report.md").c_str());
  return 0;
}

}  // namespace fesarm
