#include "studies/jagodnik2010/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <locale>
#include <sstream>

#include "engine/atomic_file.h"
#include "optimisation/process_group.h"
#include "studies/jagodnik2010/controller_structure.h"
#include "studies/jagodnik2010/paper_values.h"
#include "studies/jagodnik2010/trial_message.h"
#include "studies/jagodnik2010/reach_config.h"
#include "studies/jagodnik2010/seed_agreement.h"
#include "studies/jagodnik2010/study_translation.h"
#include "studies/exit_codes.h"
#include "studies/optimiser_config.h"
#include "studies/plot_script.h"
#include "studies/output_directory.h"
#include "studies/problem_file.h"
#include "studies/stop_signal.h"
#include "studies/study/study_optimisation.h"
#include "studies/study/study_ranks.h"
#include "studies/version.h"

namespace fesarm {

namespace fs = std::filesystem;

namespace {

// The optimisers' own checks (validate() of cmaes.h and simulated_annealing.h)
// on every combination of settings and dimension this study will run, so
// that a setting the optimiser refuses is refused here, naming its key,
// before the output directory is touched.
void require_valid_optimiser_settings(const Config& c, const Jagodnik2010StudyConfig& s) {
  for (const std::string& structure : s.controllers) {
    const int n = parameter_count(gain_structure_from_string(structure));
    if (s.optimiser == "sa") {
      SimulatedAnnealingSettings sa = s.sa;
      sa.speculation = std::max(1, s.sa_speculation);
      require_valid(c, sa, n);
    }
    if (s.optimiser == "cmaes") require_valid(c, s.cmaes, n);
    if (s.optimiser == "cmaes" && s.warm_start) {
      CmaesSettings warm = s.cmaes;
      warm.initial_sigma = s.warm_start_sigma;
      require_valid(c, warm, n, {{"initial_sigma", "study.warm_start_sigma"}});
    }
  }
  // The Discussion's extra CMA-ES runs (P-only, PID, too-low W).
  CmaesSettings extra = s.cmaes;
  extra.max_evaluations = s.extra_run_evaluations;
  const std::map<std::string, std::string> renamed{{"max_evaluations", "figures.extra_run_evaluations"}};
  if (s.p_only_comparison) require_valid(c, extra, parameter_count(GainStructure::p_only1), renamed);
  if (s.pid_comparison) require_valid(c, extra, parameter_count(GainStructure::pid3), renamed);
  if (s.low_weight_per_N > 0.0) require_valid(c, extra, parameter_count(GainStructure::shared2), renamed);
}

}  // namespace

Jagodnik2010StudyConfig read_jagodnik2010_study_config(const Config& c, const MuscleRegistry& registry) {
  Jagodnik2010StudyConfig s;
  s.arm = read_arm_options(c, registry);
  s.trial = read_trial_settings(c);

  s.controllers = c.strings("study.controllers", std::vector<std::string>{"2"}, {"24", "16", "2"});
  s.optimiser = c.string("study.optimiser", "cmaes", {"sa", "cmaes"});
  s.seeds.clear();
  for (double seed : c.numbers("study.seeds", std::vector<double>{1}, 0, 1, 1e15)) {
    if (seed != std::floor(seed)) c.fail("study.seeds", "seeds must be whole numbers");
    s.seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  s.effort_weight_per_N = c.number("study.effort_weight_per_N", 0.05, 0.0, 100.0);
  s.threads = static_cast<int>(c.integer("study.threads", 2, 1, 256));
  const auto kpkd = c.numbers("study.initial_kp_kd", std::vector<double>{1.0, 0.2}, 2, -2, 2);
  s.initial_kp_kd << kpkd[0], kpkd[1];
  s.gain_bound = c.number("study.gain_bound", 2.0, 0.0, 100.0, true);
  s.warm_start = c.boolean("study.warm_start", false);
  s.warm_start_sigma = c.number("study.warm_start_sigma", 0.025, 0.0, 1.0, true);

  s.sa = read_sa_settings(c);
  // 0: as many trial points as keep every rank and thread busy (12 movements each).
  s.sa_speculation = static_cast<int>(c.integer("sa.speculation", 0, 0, 100000));
  s.cmaes = read_cmaes_settings(c);

  // At most 10^5: table4_trials.csv holds one ~200-byte row per task, test and controller.
  s.evaluation_tasks = static_cast<int>(c.integer("evaluation.tasks", 1000, 1, 100000));
  s.evaluation_seed = static_cast<std::uint64_t>(c.integer("evaluation.seed", 2010, 0, 1L << 62));
  s.robustness_seed = static_cast<std::uint64_t>(c.integer("evaluation.robustness_seed", 4, 0, 1L << 62));
  s.friction_test_Nm = c.number("evaluation.friction_Nm", 1.0, 0.0, 100.0);
  s.mass_test_scale = c.number("evaluation.mass_scale", 2.0, 0.0, 100.0, true);
  s.friction_test_law = c.string("evaluation.friction_model", "tanh", {"tanh", "stick_slip"}) == "stick_slip"
                            ? FrictionLaw::stick_slip
                            : FrictionLaw::tanh;
  require_events_supported(c, s.friction_test_law, s.trial.simulation, "evaluation.friction_model");
  require_events_supported(c, s.arm.friction_law, s.trial.simulation, "arm.friction_model");
  s.reading.steady_start = c.string("evaluation.ss_error_start", "last_entry", {"last_entry", "first_entry"}) == "first_entry"
                               ? Table4Reading::SteadyStart::first_entry
                               : Table4Reading::SteadyStart::last_entry;
  s.reading.joints = c.string("evaluation.ss_error_joints", "rms", {"rms", "average"}) == "average"
                         ? Table4Reading::JointCombination::average
                         : Table4Reading::JointCombination::rms;
  s.reading.failure = c.string("evaluation.failure_rule", "outside_at_end", {"outside_at_end", "never_within"}) == "never_within"
                          ? Table4Reading::Failure::never_within
                          : Table4Reading::Failure::outside_at_end;
  s.robustness_draw_per_arm = c.string("evaluation.robustness_draw", "per_trial", {"per_trial", "per_arm"}) == "per_arm";
  const auto range = c.numbers("evaluation.robustness_strength_range", std::vector<double>{0.0, 1.0}, 2, 0.0, 10.0);
  if (!(range[0] <= range[1]))
    c.fail("evaluation.robustness_strength_range", "needs [min, max] with min <= max");
  s.robustness_strength_min = range[0];
  s.robustness_strength_max = range[1];
  s.robustness_start_at_stimulation =
      c.string("evaluation.robustness_initial_state", "relaxed", {"relaxed", "equilibrium"}) == "equilibrium";
  s.tests = c.strings("evaluation.tests", s.tests, {"generality", "robustness", "friction", "doubled_mass"});
  s.p_only_comparison = c.boolean("figures.p_only_comparison", true);
  s.pid_comparison = c.boolean("figures.pid_comparison", true);
  s.pid_demo_ki = c.number("figures.pid_demo_ki", 2.0, 0.0, 100.0);
  s.low_weight_per_N = c.number("figures.low_weight_per_N", 0.005, 0.0, 100.0);
  s.extra_run_evaluations = c.integer("figures.extra_run_evaluations", 120, 1, 1000000);
  s.make_figures = c.boolean("figures.plot", true);
  c.reject_unknown();
  require_valid_optimiser_settings(c, s);
  return s;
}

namespace {

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "nan";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}
// The Table 4 readings in force (issue 30; docs/jagodnik2010.md).
std::string readings_sentence(const Jagodnik2010StudyConfig& cfg) {
  using R = Table4Reading;
  return std::string("Table 4 readings: SS error from the ") +
         (cfg.reading.steady_start == R::SteadyStart::first_entry ? "first" : "last") + " entry into the " +
         num(cfg.trial.success_band_deg, 1) + "° band, " +
         (cfg.reading.joints == R::JointCombination::average ? "mean of the shoulder's and elbow's RMS"
                                                             : "RMS over both joints") +
         "; failed = " +
         (cfg.reading.failure == R::Failure::never_within ? "a joint never within the band"
                                                          : "a joint outside the band at t = T") +
         "; robustness strengths Fmax × U(" + num(cfg.robustness_strength_min, 2) + ", " +
         num(cfg.robustness_strength_max, 2) + ") " +
         (cfg.robustness_draw_per_arm ? "drawn once for all tasks" : "per trial and muscle") + ", muscles starting " +
         (cfg.robustness_start_at_stimulation ? "in equilibrium at the controller's u(0)" : "relaxed") +
         "; friction test " + (cfg.friction_test_law == FrictionLaw::stick_slip ? "stick–slip" : "tanh") + " (" +
         num(cfg.friction_test_Nm, 2) + " N·m).";
}

std::string pct(double ours, double paper) {
  if (!std::isfinite(ours) || paper == 0.0) return "";
  return num(100.0 * (ours - paper) / paper, 1) + " %";
}

// The study's computations, all on the generic study (studies/study/): its
// config translated (study_translation.h), its movements as jobs over every
// rank and thread, its optimisation runs.
class Study {
 public:
  Study(const Jagodnik2010StudyConfig& cfg, const StudyConfig& study, const MuscleRegistry& reg, fs::path out,
        const StudyJobs& jobs, BatchEvaluator& evaluator)
      : cfg_(cfg), study_(study), reg_(reg), out_(std::move(out)), jobs_(jobs), evaluator_(evaluator) {}

  // Eq. (4)-(6) on the 12 training tasks with effort weight w.
  PooledCost training(const Eigen::MatrixXd& G, double w) const {
    const auto trials = run_study_jobs(evaluator_, jobs_, 0, {G})[0];
    const auto terms = cost_terms(trials, study_.reading);
    PooledCost c;
    c.cost = weighted_cost(trials, {{"error_deg", 1.0}, {"effort_N", w}}, study_.reading);
    c.error_deg = terms.at("error_deg");
    c.effort_N = terms.at("effort_N");
    return c;
  }
  // Test `test` (its index in cfg.tests) under G.
  std::vector<TrialOutcome> test_trials(std::size_t test, const Eigen::MatrixXd& G) const {
    const std::vector<StudyTrial> trials = run_study_jobs(evaluator_, jobs_, static_cast<int>(test) + 1, {G})[0];
    std::vector<TrialOutcome> out;
    for (const StudyTrial& t : trials) out.push_back(t.outcome);
    return out;
  }
  const PreparedArm& test_arm(std::size_t test) const { return jobs_.arm(static_cast<int>(test) + 1); }

  // The run of controller `name` (a structure or one of kJagodnikExtraRuns) with `seed`.
  OptimisationRun optimise(const std::string& name, std::uint64_t seed, const std::vector<OptimisationRun>& earlier) const {
    for (const StudyController& k : study_.controllers)
      if (k.name == name)
        return run_optimisation(controller_run(study_, k, seed, earlier, out_.string(), evaluator_.workers()),
                                evaluator_, jobs_, study_.reading);
    throw std::logic_error("no controller " + name);
  }

  // The Discussion's PID remark ("could leave muscles activated when the
  // reaching target has been achieved"): on the 12 training tasks, the
  // summed excitation of the six muscles at t = T (mean over tasks) and the
  // steady-state error (mean over successful tasks).
  struct AtTarget {
    double excitation_sum = 0.0;
    double ss_error_deg = 0.0;
    int failed = 0;
  };
  AtTarget at_target(const Eigen::MatrixXd& G) const {
    class LastExcitation final : public SampleObserver {
     public:
      void on_sample(double, const ArmSystem& system, const double*) override {
        sum = system.data().excitation.sum();
      }
      double sum = 0.0;
    };
    AtTarget r;
    int successful = 0;
    for (std::size_t i = 0; i < study_.training.size(); ++i) {
      LastExcitation last;
      const TrialOutcome t =
          run_study_trial(study_.arm, jobs_.arm(0), reg_, G, study_.training[i], i, study_.trial, &last).outcome;
      r.excitation_sum += last.sum / static_cast<double>(study_.training.size());
      const double ss = t.metrics.steady_state_error_deg(cfg_.reading);
      if (t.metrics.failed_under(cfg_.reading)) {
        ++r.failed;
      } else if (std::isfinite(ss)) {
        r.ss_error_deg += ss;
        ++successful;
      }
    }
    r.ss_error_deg = successful ? r.ss_error_deg / successful : std::nan("");
    return r;
  }

  // Fig. 4's movement, (20, 20) -> (80, 80) deg.
  void record_movement(const Eigen::MatrixXd& G, const std::string& file) const {
    record_study_movement(study_.arm, jobs_.arm(0), reg_, G, StudyTask{Eigen::Vector2d(20, 20), Eigen::Vector2d(80, 80)},
                          study_.trial, (out_ / file).string());
  }

 private:
  const Jagodnik2010StudyConfig& cfg_;
  const StudyConfig& study_;
  const MuscleRegistry& reg_;
  fs::path out_;
  const StudyJobs& jobs_;
  BatchEvaluator& evaluator_;
};

// Everything that changes the cost function, as TOML. A checkpointed run
// may only be resumed with the same problem.
std::string problem_definition(const Jagodnik2010StudyConfig& cfg, const MuscleRegistry& reg) {
  std::ostringstream s;
  s << "# the problem these checkpoints belong to; resuming requires the same\n"
    << toml::table{{"arm", arm_table(cfg.arm)},
                   {"muscle", muscle_table(cfg.arm, reg)},
                   {"integrator", integrator_table(cfg.trial.simulation)},
                   {"task", toml::table{{"duration_s", cfg.trial.simulation.duration_s},
                                        {"initial_activation", cfg.trial.initial_activation},
                                        {"success_band_deg", cfg.trial.success_band_deg}}},
                   {"study", toml::table{{"effort_weight_per_N", cfg.effort_weight_per_N},
                                         {"warm_start", cfg.warm_start},
                                         {"warm_start_sigma", cfg.warm_start_sigma},
                                         {"gain_bound", cfg.gain_bound},
                                         {"optimiser", cfg.optimiser}}}}
    << "\n";
  return s.str();
}

}  // namespace

namespace {

// --merge: the shard folders' finished checkpoints into out/checkpoints,
// after checking that each shard solved this problem.
void merge_shards(const std::vector<std::string>& dirs, const fs::path& out, const std::string& problem) {
  fs::create_directories(out / "checkpoints");
  for (const std::string& d : dirs) {
    const fs::path dir(d);
    if (!fs::is_directory(dir / "checkpoints"))
      throw BadInput("--merge '" + d + "': not a shard folder of fesarm jagodnik2010 (no checkpoints/)");
    check_shard_folder(d, problem, "fesarm jagodnik2010");
    for (const auto& e : fs::directory_iterator(dir / "checkpoints")) {
      if (e.path().extension() != ".ckpt") continue;
      const std::string text = read_file(e.path().string());
      const fs::path target = out / "checkpoints" / e.path().filename();
      if (fs::exists(target) && read_file(target.string()) != text)
        throw BadInput("--merge: " + e.path().filename().string() + " differs between '" + d + "' and " +
                       target.string());
      write_file_atomically(target.string(), text);
    }
  }
}

}  // namespace

int run_jagodnik2010_study(const std::string& config_path, const std::string& out_dir,
                           const std::vector<std::string>& overrides, const std::string& command_line,
                           const StudyParts& parts) {
  // Under mpirun / srun: rank 0 runs the study, the others its trials.
  const std::unique_ptr<ProcessGroup> group = start_process_group();
  if (!group->is_root()) return serve_study_movements(*group, config_path, overrides, read_jagodnik2010_as_study);
  const auto wall0 = std::chrono::steady_clock::now();
  // Locked before the config is read; only a finished study has a report.
  OutputDirectory out_directory(out_dir, {"report.md"});
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  const Config config = Config::from_file(config_path, overrides);
  Jagodnik2010StudyConfig cfg = read_jagodnik2010_study_config(config, registry);
  cfg.trial.simulation.stop_requested = stop_signal_received;  // honoured inside a trial's integration
  const fs::path out(out_dir);
  out_directory.create();
  const bool shard = parts.shard.count > 1;
  if (shard && cfg.warm_start)
    throw BadInput("--shard with study.warm_start = true: a structure starts from a smaller one's result, so the "
                   "runs are not independent; run without --shard or with warm_start = false");
  if (shard && !parts.merge_dirs.empty()) throw BadInput("--shard and --merge: give one of them");
  require_same_problem(out / "problem.toml", problem_definition(cfg, registry));
  if (!parts.merge_dirs.empty()) merge_shards(parts.merge_dirs, out, problem_definition(cfg, registry));
  install_stop_signal_handlers();
  // The other ranks parse the very text rank 0 read (no shared file system
  // needed for the config; files it names must be readable on every node).
  group->broadcast(read_file(config_path));
  const StudyConfig study_cfg = jagodnik2010_as_study(cfg, registry);
  const StudyJobs jobs(study_cfg, registry);
  const std::unique_ptr<BatchEvaluator> evaluator = group->evaluator(std::cref(jobs), cfg.threads, trial_request_kind);
  if (group->size() > 1)
    std::fprintf(stderr, "== %s, %d threads each: trials spread over %d workers\n", group->description().c_str(),
                 cfg.threads, evaluator->workers());
  const Study study(cfg, study_cfg, registry, out, jobs, *evaluator);

  // 1. Optimisation (Table 3), every controller and seed.
  std::vector<OptimisationRun> runs;
  std::size_t run_index = 0;
  for (const std::string& c : cfg.controllers)
    for (std::uint64_t seed : cfg.seeds) {
      if (shard && !parts.shard.takes(run_index++)) continue;
      runs.push_back(study.optimise(c, seed, runs));
      if (runs.back().interrupted) {
        std::fprintf(stderr, "interrupted: checkpoint written; re-run the same command to resume\n");
        return 130;
      }
    }
  if (shard) {
    write_file_atomically((out / "shard_done.txt").string(), "shard " + std::to_string(parts.shard.index) + "/" +
                                                                 std::to_string(parts.shard.count) + " of " +
                                                                 config_path + ": " + std::to_string(runs.size()) +
                                                                 " optimisation run(s) done\n");
    std::fprintf(stderr, "shard %d/%d: %zu optimisation run(s) finished in %s/checkpoints; when every shard is done: "
                 "fesarm jagodnik2010 CONFIG --out FINAL --merge SHARD_DIR...\n",
                 parts.shard.index, parts.shard.count, runs.size(), out.string().c_str());
    return kExitSuccess;
  }
  // Best run per controller; every run is compared with it in seed_agreement.csv.
  std::vector<OptimisationRun> best;
  std::string runs_csv =
      "controller,optimiser,seed,cost,evaluations,session_evaluations,resumed,stop_reason,session_wall_s,parameters\n";
  for (const std::string& c : cfg.controllers) best.push_back(*best_run(runs, c));
  for (const auto& r : runs) {
    runs_csv += r.controller + "," + r.method + "," + std::to_string(r.seed) + "," + num(r.cost, 6) + "," +
                std::to_string(r.evaluations) + "," + std::to_string(r.session_evaluations) + "," +
                (r.resumed ? "true" : "false") + "," + r.stop_reason + "," + num(r.wall_s, 1) + ",";
    for (Eigen::Index i = 0; i < r.parameters.size(); ++i) runs_csv += (i ? " " : "") + num(r.parameters[i], 6);
    runs_csv += "\n";
  }
  write_file_atomically((out / "optimisation_runs.csv").string(), runs_csv);
  std::vector<SeedRun> seed_runs;
  for (const auto& r : runs) seed_runs.push_back({r.controller, r.seed, r.cost, r.gains});
  const std::vector<SeedAgreement> agreement = seed_agreement(seed_runs);
  write_file_atomically((out / "seed_agreement.csv").string(), seed_agreement_csv(agreement));
  const std::string agreement_md = seed_agreement_markdown(agreement);

  // 2. Table 3: the optimised controllers on the 12 training tasks.
  std::string t3csv = "controller,quantity,paper,fesarm,difference_percent\n";
  std::string t3md = "| controller | cost (paper) | cost (fesarm) | Δ | error ° (paper) | error ° (fesarm) | Δ | effort N (paper) | effort N (fesarm) | Δ |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<PooledCost> table3;
  // Tables 3 and 4 at full precision (compared with `fesarm study`, docs/study.md).
  std::string exact = "controller,test,quantity,value\n";
  auto exact_row = [&exact](const std::string& controller, const std::string& test, const char* q, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    exact += controller + "," + test + "," + q + "," + buf + "\n";
  };
  for (const auto& b : best) {
    const PooledCost pc = study.training(b.gains, cfg.effort_weight_per_N);
    table3.push_back(pc);
    exact_row(b.controller, "training", "cost", pc.cost);
    exact_row(b.controller, "training", "error_deg", pc.error_deg);
    exact_row(b.controller, "training", "effort_N", pc.effort_N);
    const auto* p = jagodnik2010_paper::table3(b.controller);
    const double pv[3] = {p->cost, p->error_deg, p->effort_N}, ov[3] = {pc.cost, pc.error_deg, pc.effort_N};
    const char* q[3] = {"cost", "error_deg", "effort_N"};
    t3md += "| " + b.controller;
    for (int k = 0; k < 3; ++k) {
      t3csv += b.controller + "," + q[k] + "," + num(pv[k], 2) + "," + num(ov[k], 3) + "," +
               num(100 * (ov[k] - pv[k]) / pv[k], 2) + "\n";
      t3md += " | " + num(pv[k], 2) + " | " + num(ov[k], 2) + " | " + pct(ov[k], pv[k]);
    }
    t3md += " |\n";
  }
  write_file_atomically((out / "table3.csv").string(), t3csv);

  // Gains of every optimised controller.
  std::string gains_csv = "controller,muscle,G_phi1,G_phi2,G_phi1dot,G_phi2dot\n";
  for (const auto& b : best)
    for (int m = 0; m < 6; ++m) {
      gains_csv += b.controller + "," + jagodnik2010_muscles()[static_cast<std::size_t>(m)].name;
      for (int k = 0; k < 4; ++k) gains_csv += "," + num(b.gains(m, k), 6);
      gains_csv += "\n";
    }
  write_file_atomically((out / "gains.csv").string(), gains_csv);

  // 3. Table 4.
  std::string t4csv = "controller,test,quantity,paper,fesarm,difference_percent\n";
  std::string t4md = "| controller | test | error ° (paper / fesarm) | SS error ° (paper / fesarm) | effort N (paper / fesarm) | failed (paper / fesarm, of " +
                     std::to_string(cfg.evaluation_tasks) + ") |\n|---|---|---|---|---|---|\n";
  std::map<std::string, std::map<std::string, TestSummary>> table4;
  std::string t4trials = "controller,test,task,start_phi1_deg,start_phi2_deg,target_phi1_deg,target_phi2_deg";
  for (const auto& m : jagodnik2010_muscles()) t4trials += std::string(",strength_") + m.name;
  t4trials += ",error_deg,ss_error_deg,effort_N,final_error_phi1_deg,final_error_phi2_deg,failed,integrated"
              ",ss_last_rms_deg,ss_last_average_deg,ss_first_rms_deg,ss_first_average_deg,outside_at_end,never_within\n";
  const auto table4_start = std::chrono::steady_clock::now();
  const std::size_t table4_runs = best.size() * cfg.tests.size();
  std::size_t table4_done = 0;
  for (const auto& b : best)
    for (std::size_t ti = 0; ti < cfg.tests.size(); ++ti) {
      const std::string& test = cfg.tests[ti];
      const auto& arms = study.test_arm(ti).jagodnik;
      const auto trials = study.test_trials(ti, b.gains);
      const std::vector<StudyTask>& tasks = study_cfg.tests[ti].tasks;
      const TestSummary s = summarise(trials, cfg.reading);
      for (std::size_t i = 0; i < trials.size(); ++i) {  // one row per trial, for inspecting failures
        const ReachingMetrics& m = trials[i].metrics;
        const Jagodnik2010ArmOptions& a = arms.size() == 1 ? arms[0] : arms[i];
        t4trials += b.controller + "," + test + "," + std::to_string(i);
        for (int j = 0; j < 2; ++j) t4trials += "," + num(tasks[i].start_deg[j], 4);
        for (int j = 0; j < 2; ++j) t4trials += "," + num(tasks[i].target_deg[j], 4);
        for (double k : a.strength_scale) t4trials += "," + num(k, 4);
        const bool failed = m.failed_under(cfg.reading) || !trials[i].integrated;
        t4trials += "," + num(m.error_deg(), 4) + "," + num(m.steady_state_error_deg(cfg.reading), 4) + "," +
                    num(m.effort_N(), 4) + "," + num(m.final_error_deg[0], 4) + "," + num(m.final_error_deg[1], 4) +
                    "," + (failed ? "1" : "0") + "," + (trials[i].integrated ? "1" : "0");
        // Every SS reading without a failure rule applied (NaN: no such phase), and both rules.
        using R = Table4Reading;
        for (auto start : {R::SteadyStart::last_entry, R::SteadyStart::first_entry})
          for (auto joints : {R::JointCombination::rms, R::JointCombination::average}) {
            R r;
            r.steady_start = start;
            r.joints = joints;
            t4trials += "," + num(m.steady_phase_error_deg(r), 4);
          }
        R never;
        never.failure = R::Failure::never_within;
        t4trials += std::string(",") + (m.failed ? "1" : "0") + "," + (m.failed_under(never) ? "1" : "0") + "\n";
      }
      {  // progress: Table 4 on 1000 tasks takes minutes
        ++table4_done;
        const double elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - table4_start).count();
        const double eta_s = elapsed_s / table4_done * (table4_runs - table4_done);
        std::printf("[table4] controller %s, %s: %d trials, %d failed (%zu of %zu, %.0f s, ETA %.0f s)\n",
                    b.controller.c_str(), test.c_str(), s.trials, s.failed, table4_done, table4_runs, elapsed_s,
                    eta_s);
        std::fflush(stdout);
      }
      table4[b.controller][test] = s;
      exact_row(b.controller, test, "mean_error_deg", s.mean_error_deg);
      exact_row(b.controller, test, "mean_ss_error_deg", s.mean_ss_error_deg);
      exact_row(b.controller, test, "mean_effort_N", s.mean_effort_N);
      exact_row(b.controller, test, "failed", s.failed);
      const auto* p = jagodnik2010_paper::table4(b.controller, test);
      const double fail_paper_scaled = p->failed * cfg.evaluation_tasks / 1000.0;
      t4csv += b.controller + "," + test + ",error_deg," + num(p->error_deg, 2) + "," + num(s.mean_error_deg, 3) + "," + num(100 * (s.mean_error_deg - p->error_deg) / p->error_deg, 2) + "\n";
      t4csv += b.controller + "," + test + ",ss_error_deg," + num(p->ss_error_deg, 2) + "," + num(s.mean_ss_error_deg, 3) + "," + num(100 * (s.mean_ss_error_deg - p->ss_error_deg) / p->ss_error_deg, 2) + "\n";
      t4csv += b.controller + "," + test + ",effort_N," + num(p->effort_N, 2) + "," + num(s.mean_effort_N, 3) + "," + num(100 * (s.mean_effort_N - p->effort_N) / p->effort_N, 2) + "\n";
      t4csv += b.controller + "," + test + ",failed_per_1000," + std::to_string(p->failed) + "," + num(1000.0 * s.failed / s.trials, 1) + ",\n";
      t4md += "| " + b.controller + " | " + test + " | " + num(p->error_deg, 2) + " / " + num(s.mean_error_deg, 2) + " (" + pct(s.mean_error_deg, p->error_deg) + ") | " +
              num(p->ss_error_deg, 2) + " / " + num(s.mean_ss_error_deg, 2) + " (" + pct(s.mean_ss_error_deg, p->ss_error_deg) + ") | " +
              num(p->effort_N, 2) + " / " + num(s.mean_effort_N, 2) + " (" + pct(s.mean_effort_N, p->effort_N) + ") | " +
              num(fail_paper_scaled, 1) + " / " + std::to_string(s.failed) +
              (s.integration_failures ? " (" + std::to_string(s.integration_failures) + " integrator failures)" : "") +
              (s.no_steady_phase ? " (" + std::to_string(s.no_steady_phase) + " successful without a steady phase)" : "") + " |\n";
    }
  write_file_atomically((out / "table4.csv").string(), t4csv);
  write_file_atomically((out / "table4_trials.csv").string(), t4trials);
  write_file_atomically((out / "results_exact.csv").string(), exact);

  // 4. Figures: Fig. 4 and the Discussion's comparisons.
  // Fig. 4 is the 24-parameter controller; without it, the first one studied.
  const OptimisationRun* fig4_ptr = &best.front();
  for (const auto& b : best)
    if (b.controller == "24") fig4_ptr = &b;
  const OptimisationRun& fig4 = *fig4_ptr;
  study.record_movement(fig4.gains, "fig4_timeseries.csv");
  std::string extras;
  if (cfg.p_only_comparison) {
    const auto p = study.optimise("p_only", 1, best);
    if (p.interrupted) return 130;
    study.record_movement(p.gains, "p_only_timeseries.csv");
    const PooledCost pc = study.training(p.gains, cfg.effort_weight_per_N);
    extras += "- P-only controller (Discussion), Kp = " + num(p.parameters[0], 4) + ": 12-task cost " + num(pc.cost, 3) +
              " (error " + num(pc.error_deg, 2) + "°, effort " + num(pc.effort_N, 2) + " N).\n";
  }
  if (cfg.pid_comparison) {
    // Warm start: the best 2-parameter PD controller with Ki = 0.
    const OptimisationRun* pd2 = best_run(best, "2");
    const auto pid = study.optimise("pid", 1, best);
    if (pid.interrupted) return 130;
    study.record_movement(pid.gains, "pid_timeseries.csv");
    const PooledCost pc = study.training(pid.gains, cfg.effort_weight_per_N);
    const auto with_i = study.at_target(pid.gains);
    extras += "- PID controller (Discussion; shared Kp, Kd and integral gain Ki, warm-started from " +
              std::string(pd2 ? "the 2-parameter PD optimum" : "the initial PD gains") + " with Ki = 0): Kp = " +
              num(pid.parameters[0], 4) + ", Kd = " + num(pid.parameters[1], 4) + ", Ki = " + num(pid.parameters[2], 4) +
              " rad⁻¹ s⁻¹; 12-task cost " + num(pc.cost, 3) + " (error " + num(pc.error_deg, 2) + "°, effort " +
              num(pc.effort_N, 2) + " N). At t = T on the 12 training tasks: summed excitation of the six muscles " +
              num(with_i.excitation_sum, 4) + ", SS error " + num(with_i.ss_error_deg, 3) + "°, " +
              std::to_string(with_i.failed) + " failed";
    if (pd2) {
      study.record_movement(pd2->gains, "pd2_timeseries.csv");
      const auto without_i = study.at_target(pd2->gains);
      extras += "; the 2-parameter PD: " + num(without_i.excitation_sum, 4) + ", " + num(without_i.ss_error_deg, 3) +
                "°, " + std::to_string(without_i.failed) + " failed";
    }
    extras += ".\n";
    if (pd2 && cfg.pid_demo_ki > 0.0) {
      // Not optimised: the PD optimum with a fixed integral gain, to show
      // what integral action does at the target.
      Eigen::VectorXd p(3);
      p << parameters_from_gains(GainStructure::shared2, pd2->gains), cfg.pid_demo_ki;
      const Eigen::MatrixXd G = gain_matrix(GainStructure::pid3, p);
      study.record_movement(G, "pid_demo_timeseries.csv");
      const PooledCost dc = study.training(G, cfg.effort_weight_per_N);
      const auto demo = study.at_target(G);
      extras += "- The 2-parameter PD optimum plus a fixed Ki = " + num(cfg.pid_demo_ki, 3) +
                " rad⁻¹ s⁻¹ (`figures.pid_demo_ki`, not optimised): 12-task cost " + num(dc.cost, 3) + " (error " +
                num(dc.error_deg, 2) + "°, effort " + num(dc.effort_N, 2) + " N); at t = T: summed excitation " +
                num(demo.excitation_sum, 4) + ", SS error " + num(demo.ss_error_deg, 3) + "°, " +
                std::to_string(demo.failed) + " failed.\n";
    }
  }
  if (cfg.low_weight_per_N > 0.0) {
    const auto lw = study.optimise("low_weight", 1, best);
    if (lw.interrupted) return 130;
    study.record_movement(lw.gains, "low_weight_timeseries.csv");
    const PooledCost pc = study.training(lw.gains, cfg.low_weight_per_N);
    extras += "- 2-parameter controller optimised with too low W = " + num(cfg.low_weight_per_N, 4) + " N⁻¹: Kp = " +
              num(lw.parameters[0], 3) + ", Kd = " + num(lw.parameters[1], 3) + "; error " + num(pc.error_deg, 2) +
              "°, effort " + num(pc.effort_N, 2) + " N.\n";
  }
  std::string figures_note;
  if (cfg.make_figures) figures_note = run_plot_script("studies/jagodnik2010/plot_figures.py", out.string());

  // 5. Targets (issue 3) and the report.
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::string targets;
  auto line = [&](bool met, const std::string& text) { targets += std::string("- ") + (met ? "**met**: " : "**missed**: ") + text + "\n"; };
  for (std::size_t i = 0; i < best.size(); ++i) {
    const auto* p = jagodnik2010_paper::table3(best[i].controller);
    const double d = (table3[i].cost - p->cost) / p->cost;
    line(std::fabs(d) <= 0.05, "Table 3 cost of controller " + best[i].controller + " within ±5 % of " + num(p->cost, 2) + ": " + num(table3[i].cost, 3) + " (" + pct(table3[i].cost, p->cost) + ")");
  }
  if (best.size() == 3) {
    line(table3[2].cost < table3[1].cost && table3[1].cost < table3[0].cost, "costs ordered 24 < 16 < 2");
  }
  for (const auto& b : best) {
    auto& t = table4[b.controller];
    const auto* pg = jagodnik2010_paper::table4(b.controller, "generality");
    if (t.count("generality")) {
      const auto& g = t["generality"];
      line(std::fabs(g.mean_error_deg - pg->error_deg) <= 0.1 * pg->error_deg && std::fabs(g.mean_effort_N - pg->effort_N) <= 0.1 * pg->effort_N && g.failed == 0,
           "controller " + b.controller + ": generality error and effort within ±10 %, 0 failed: " + num(g.mean_error_deg, 2) + "°, " + num(g.mean_effort_N, 2) + " N, " + std::to_string(g.failed) + " failed");
      if (t.count("friction")) {
        const double r = t["friction"].mean_ss_error_deg / g.mean_ss_error_deg;
        line(r >= 2.0 && r <= 4.0, "controller " + b.controller + ": friction SS error 2–4× generality: " + num(r, 2) + "× (paper " + num(jagodnik2010_paper::table4(b.controller, "friction")->ss_error_deg / pg->ss_error_deg, 2) + "×)");
      }
      if (t.count("doubled_mass")) {
        const auto& dm = t["doubled_mass"];
        const double r = dm.mean_effort_N / g.mean_effort_N - 1.0;
        line(r >= 0.25 && r <= 0.5 && dm.failed == 0, "controller " + b.controller + ": doubled-mass effort 25–50 % above generality, 0 failures: +" + num(100 * r, 1) + " %, " + std::to_string(dm.failed) + " failed");
      }
    }
    if (t.count("robustness")) {
      const double per1000 = 1000.0 * t["robustness"].failed / t["robustness"].trials;
      line(per1000 >= 50 && per1000 <= 200, "controller " + b.controller + ": robustness failures 50–200 per 1000: " + num(per1000, 0));
    }
  }

  std::ostringstream rep;
  rep << "# Jagodnik & van den Bogert 2010 in fesarm\n\n"
      << "Generated by `" << command_line << "` (fesarm " << kVersion << "), config `" << config_path
      << "`, wall time " << num(wall / 60.0, 1) << " min this session. Optimiser: " << cfg.optimiser
      << (cfg.warm_start ? " (each structure warm-started from the smaller structure's optimum)" : "")
      << ", seeds:";
  for (auto s : cfg.seeds) rep << ' ' << s;
  rep << "; evaluation: " << cfg.evaluation_tasks << " random tasks (seed " << cfg.evaluation_seed
      << "), robustness strengths seed " << cfg.robustness_seed << ". " << readings_sentence(cfg)
      << " Effective muscle constants:";
  for (const auto& [k, v] : registry.resolve_constants(cfg.arm.muscle_model, cfg.arm.muscle_constants)) rep << ' ' << k << " = " << v << ';';
  rep << "\n\n## Table 3 — optimised controllers on the 12 training tasks\n\n" << t3md
      << "\nTolerance: ±5 % on the cost (issue 3).\n\n## Table 4 — tests on random tasks\n\n" << t4md
      << "\nfesarm's failed count is out of " << cfg.evaluation_tasks
      << " tasks; the paper's count is scaled to the same number of tasks. Mean error and effort are means "
         "over trials of eq. (5)/(6); SS error is the mean over successful trials.\n\n"
      << "## Targets\n\n" << targets << "\n## Optimisation runs\n\nSee `optimisation_runs.csv` (cost, evaluations, stop reason, gains per seed) "
      << "and `gains.csv` (the best gain matrix of each controller).\n\n"
      << (agreement_md.empty() ? std::string()
                               : "## Seed agreement\n\nEach run compared with the best run of its controller "
                                 "(`seed_agreement.csv`). Runs from different seeds that end at the same cost with the "
                                 "same gains found one optimum (Jagodnik 2010 §2.3.1, §3.1).\n\n" + agreement_md + "\n")
      << "## Discussion comparisons\n\n" << extras
      << "\n## Figures\n\n![Fig. 4](fig4.png)\n\n![P-only vs PD](p_only_vs_pd.png)\n\n![PID vs PD](pid_vs_pd.png)\n\n![too-low W](low_weight.png)\n" << figures_note;
  write_file_atomically((out / "report.md").string(), rep.str());
  std::printf("%s\n%s", t3md.c_str(), t4md.c_str());
  std::printf("\n%s\nreport: %s\n", targets.c_str(), (out / "report.md").c_str());
  return 0;
}

}  // namespace fesarm
