#pragma once
// One optimisation run of a scripted study: a controller's layout, bounds
// and start, minimised with simulated annealing (Goffe 1994, its trials
// `sa.speculation` at a time) or CMA-ES on a batch cost (every candidate's
// movements at once over the evaluator's workers), checkpointed and
// resumable; or "none", which only evaluates the start. The one path by
// which both `fesarm study` and `fesarm jagodnik2010` optimise.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "optimisation/cmaes.h"
#include "optimisation/simulated_annealing.h"
#include "studies/study/study_jobs.h"

namespace fesarm {

struct OptimisationRunSpec {
  std::string controller;                  // the name the tables give the run
  std::string method = "cmaes";            // "sa" | "cmaes" | "none"
  std::uint64_t seed = 1;
  GainLayout layout;
  Eigen::VectorXd lower, upper, start;     // start inside [lower, upper]
  SimulatedAnnealingSettings sa;           // seed, problem_name, checkpoint, progress, stop set here
  CmaesSettings cmaes;
  std::string problem_name;                // fingerprinted in the checkpoint
  std::string checkpoint_path;             // "" for method "none"
  std::map<std::string, double> weights;   // cost terms (cost_terms.h)
};

struct OptimisationRun {
  std::string controller, method;
  std::uint64_t seed = 0;
  Eigen::VectorXd parameters;
  Eigen::MatrixXd gains;
  double cost = 0.0;
  long evaluations = 0, session_evaluations = 0;  // session: made by this invocation
  std::string stop_reason;
  bool resumed = false, interrupted = false;
  double wall_s = 0.0;
};

// The weighted cost on the training tasks (set 0) of each parameter vector.
BatchObjective training_objective(BatchEvaluator& evaluator, const StudyJobs& jobs, const GainLayout& layout,
                                  const std::map<std::string, double>& weights, const Table4Reading& reading);

// Runs (or resumes) the optimisation; progress with ETA on stderr; Ctrl-C /
// SIGTERM (stop_signal.h) checkpoints and returns with interrupted = true.
OptimisationRun run_optimisation(const OptimisationRunSpec& spec, BatchEvaluator& evaluator, const StudyJobs& jobs,
                                 const Table4Reading& reading);

// The run of controller k with `seed` as the study declares it: its own
// method, budget and cost where it has them, else the study's; started from
// the best of `earlier` runs of k.warm_start_from if there is one (its gains
// projected onto k's layout, clipped to the bounds; CMA-ES sigma0 then
// k.warm_start_sigma); checkpoint out_dir/checkpoints/NAME_METHOD_seedS.ckpt;
// SA speculation cfg.sa_speculation, or 0: enough trials for every worker.
OptimisationRunSpec controller_run(const StudyConfig& cfg, const StudyController& k, std::uint64_t seed,
                                   const std::vector<OptimisationRun>& earlier, const std::string& out_dir,
                                   int workers);

// The best (lowest-cost, first on ties) run of `controller`; nullptr if none.
const OptimisationRun* best_run(const std::vector<OptimisationRun>& runs, const std::string& controller);

}  // namespace fesarm
