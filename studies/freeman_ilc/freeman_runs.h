#pragma once
// The independent ILC runs of one Freeman study (issue 27): one per design
// model (ilc.design_ratios; Fig. 12-14) and one per half-width of the
// ellipse sensitivity sweep ([sensitivity]). Within a run the trials are
// sequential (trial k + 1 learns from trial k, eq. 22); the runs do not
// depend on each other. So run_freeman_runs() goes in rounds: the next
// trial of every unfinished run at once, through a BatchEvaluator (this
// process's threads, or MPI ranks x threads), then records the results in
// run order. Each trial is a pure function of (run, trial index, input v),
// so the files are the same on any number of ranks and threads; only the
// caller (rank 0) writes them, each run checkpointing after every trial.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "optimisation/batch_evaluator.h"
#include "studies/freeman_ilc/freeman_study.h"
#include "studies/freeman_ilc/ilc_run.h"
#include "studies/freeman_ilc/ilc_trial.h"

namespace fesarm {

struct FreemanRun {
  enum class Kind { design_model, ellipse_width };
  Kind kind = Kind::design_model;
  double value = 0;            // the design ratio (s) or the ellipse half-width (m)
  std::string folder;          // under --out: "model_r0.07", "ellipse_w0.03"
  std::shared_ptr<const FreemanStudy> study;  // this run's (ellipse: its width, ellipse_trials)
  std::shared_ptr<const FreemanContext> ctx;  // built on `study`
  DiscreteModel design;        // the design model in the ILC update
  std::string config_digest;   // of its checkpoints (ignores the trial count: a run can be extended)
  bool write_trials = true;    // trial_XX.csv (the design models only)
  int trials() const { return study->ilc.trials; }
};

// "r0.07": the folder label of a design ratio.
std::string design_ratio_label(double ratio_s);

// Every run of the study, design models first, in config order. The same on
// every rank (a function of the study only).
std::vector<FreemanRun> freeman_runs(const FreemanStudy& s);

// The trial job: input [run index, trial index, v (N values)] -> the trial's
// result (freeman_trial_message.h), or an empty output if stop_requested
// stopped it (SIGINT/SIGTERM; it is re-run on resume).
Job freeman_trial_job(std::shared_ptr<const std::vector<FreemanRun>> runs, std::function<bool()> stop_requested);

struct FreemanRunsOutcome {
  bool finished = false;             // false: stopped (checkpoints written; re-run resumes)
  std::vector<IlcCheckpoint> runs;   // per run, as checkpointed
};

// Runs (or resumes, unless fresh) the runs `which` (indices into runs) to
// their trial counts into out_dir/<folder>; trials: an
// evaluator of freeman_trial_job over `runs`. stop_requested is polled
// between rounds. Throws BadInput for a checkpoint of another
// configuration, and what a trial throws. outcome.runs[k] is run which[k]'s.
FreemanRunsOutcome run_freeman_runs(const std::vector<FreemanRun>& runs, const std::string& out_dir, bool fresh,
                                    BatchEvaluator& trials, const std::function<bool()>& stop_requested,
                                    const std::vector<std::size_t>& which);

}  // namespace fesarm
