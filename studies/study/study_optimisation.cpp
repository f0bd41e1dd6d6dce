#include "studies/study/study_optimisation.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>

#include "optimisation/progress.h"
#include "studies/stop_signal.h"

namespace fesarm {

BatchObjective training_objective(BatchEvaluator& evaluator, const StudyJobs& jobs, const GainLayout& layout,
                                  const std::map<std::string, double>& weights, const Table4Reading& reading) {
  return [&evaluator, &jobs, layout, weights, reading](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Eigen::MatrixXd> Gs;
    for (const auto& x : xs) Gs.push_back(gains(layout, x));
    std::vector<double> f;
    for (const auto& trials : run_study_jobs(evaluator, jobs, 0, Gs)) f.push_back(weighted_cost(trials, weights, reading));
    return f;
  };
}

OptimisationRun run_optimisation(const OptimisationRunSpec& spec, BatchEvaluator& evaluator, const StudyJobs& jobs,
                                 const Table4Reading& reading) {
  OptimisationRun r;
  r.controller = spec.controller;
  r.method = spec.method;
  r.seed = spec.seed;
  const BatchObjective cost = training_objective(evaluator, jobs, spec.layout, spec.weights, reading);
  if (spec.method == "none") {
    const auto t0 = std::chrono::steady_clock::now();
    r.parameters = spec.start;
    r.gains = gains(spec.layout, spec.start);
    r.cost = cost({spec.start})[0];
    r.evaluations = r.session_evaluations = 1;
    r.stop_reason = "none";
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  std::fprintf(stderr, "== optimising controller %s (%d parameters) with %s, seed %llu; checkpoint %s\n",
               spec.controller.c_str(), spec.layout.dimension(), spec.method.c_str(),
               static_cast<unsigned long long>(spec.seed), spec.checkpoint_path.c_str());
  auto common = [&](auto settings) {  // SimulatedAnnealingSettings or CmaesSettings
    settings.seed = spec.seed;
    settings.problem_name = spec.problem_name;
    settings.checkpoint.path = spec.checkpoint_path;
    settings.progress = print_progress_to_stderr;
    settings.stop_requested = stop_signal_received;
    return settings;
  };
  std::filesystem::create_directories(std::filesystem::path(spec.checkpoint_path).parent_path());
  const Bounds bounds{spec.lower, spec.upper};
  OptimisationResult res;
  if (spec.method == "sa") {
    const SimulatedAnnealingResult sa = simulated_annealing_batch(cost, bounds, spec.start, common(spec.sa));
    res = sa;
    // What speculation bought (bench/RESULTS.md "Tree speculation"): trials
    // used per round of sa.speculation points.
    if (sa.session_rounds > 0)
      std::fprintf(stderr, "   SA speculation %s %d: %ld rounds, %ld points evaluated, %ld used (%.3f per round), acceptance %.4f\n",
                   to_string(spec.sa.speculation_mode).c_str(), spec.sa.speculation, sa.session_rounds,
                   sa.session_objective_calls, sa.session_evaluations,
                   static_cast<double>(sa.session_evaluations) / static_cast<double>(sa.session_rounds),
                   sa.evaluations > 1 ? static_cast<double>(sa.accepted) / static_cast<double>(sa.evaluations - 1) : 0.0);
  } else {
    res = cmaes(cost, bounds, spec.start, common(spec.cmaes));
  }
  r.parameters = res.x;
  r.gains = gains(spec.layout, res.x);
  r.cost = res.f;
  r.evaluations = res.evaluations;
  r.session_evaluations = res.session_evaluations;
  r.stop_reason = to_string(res.stop_reason);
  r.resumed = res.resumed;
  r.interrupted = res.stop_reason == StopReason::interrupted;
  r.wall_s = res.session_wall_time_s;
  return r;
}

OptimisationRunSpec controller_run(const StudyConfig& cfg, const StudyController& k, std::uint64_t seed,
                                   const std::vector<OptimisationRun>& earlier, const std::string& out_dir,
                                   int workers) {
  OptimisationRunSpec r;
  r.controller = k.name;
  r.method = k.method.empty() ? cfg.optimiser : k.method;
  r.seed = seed;
  r.layout = k.layout;
  r.lower = k.lower;
  r.upper = k.upper;
  r.start = k.start;
  r.weights = k.weights.empty() ? cfg.weights : k.weights;
  r.sa = cfg.sa;
  r.cmaes = cfg.cmaes;
  if (k.max_evaluations > 0) r.sa.max_evaluations = r.cmaes.max_evaluations = k.max_evaluations;
  // Any speculation gives the same result with the counter stream (simulated_annealing.h).
  r.sa.speculation = cfg.sa_speculation > 0 ? cfg.sa_speculation
                     : r.sa.random_stream == SaRandomStream::counter
                         ? std::max(1, (workers + static_cast<int>(cfg.training.size()) - 1) /
                                           std::max(1, static_cast<int>(cfg.training.size())))
                         : 1;
  if (const OptimisationRun* from = k.warm_start_from.empty() ? nullptr : best_run(earlier, k.warm_start_from)) {
    std::fprintf(stderr, "   warm start from controller %s (cost %.4f)\n", from->controller.c_str(), from->cost);
    r.start = parameters_from_gains(k.layout, from->gains).cwiseMax(k.lower).cwiseMin(k.upper);
    r.cmaes.initial_sigma = k.warm_start_sigma;
  }
  r.problem_name = !k.problem_name.empty() ? k.problem_name
                                           : "fesarm study " + cfg.arm.model + " controller " + k.name + " (" +
                                                 k.layout_name + ", " + std::to_string(k.layout.dimension()) +
                                                 " parameters)";
  if (r.method != "none")
    r.checkpoint_path = (std::filesystem::path(out_dir) / "checkpoints" /
                         (k.name + "_" + r.method + "_seed" + std::to_string(seed) + ".ckpt"))
                            .string();
  return r;
}

const OptimisationRun* best_run(const std::vector<OptimisationRun>& runs, const std::string& controller) {
  const OptimisationRun* b = nullptr;
  for (const OptimisationRun& r : runs)
    if (r.controller == controller && (!b || r.cost < b->cost)) b = &r;
  return b;
}

}  // namespace fesarm
