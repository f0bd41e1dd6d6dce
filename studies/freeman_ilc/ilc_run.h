#pragma once
// The ILC loop over trials with a checkpoint after every trial:
//   adjoint (eq. 22):   v_{k+1} = v_k + β P* e_k   (P* by time reversal)
//   norm-optimal:       v_{k+1} = v_k + (G^T G + w I)^{-1} G^T e_k
// The checkpoint (text, exact doubles, written with write_file_atomically)
// holds the next trial's index, its input and the history of norms; a run
// resumed from it continues bit-identically.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "studies/freeman_ilc/ilc_trial.h"
#include "studies/freeman_ilc/linear_design.h"

namespace fesarm {

struct IlcCheckpoint {
  std::string config_digest = "none";  // FNV-1a of the effective config + design model
  int next_trial = 0;
  Eigen::VectorXd v;
  std::vector<double> rms_hand_error_mm, rms_thf_error_deg;
};
std::string to_text(const IlcCheckpoint& c);
// Throws std::runtime_error naming `source` if the text is malformed.
IlcCheckpoint checkpoint_from_text(const std::string& text, const std::string& source);

// One ILC update given the design model (algorithm from settings).
class IlcUpdate {
 public:
  IlcUpdate(const DiscreteModel& model, const IlcSettings& settings, int N);
  Eigen::VectorXd next(const Eigen::VectorXd& v, const Eigen::VectorXd& e) const;

 private:
  DiscreteModel model_;
  IlcSettings settings_;
  Eigen::MatrixXd G_, H_;  // norm-optimal only: G and (G^T G + w I)^{-1} G^T
};

struct IlcRunOptions {
  std::string out_dir;        // trial CSVs, norms.csv, checkpoint.txt
  bool resume = true;         // continue from out_dir/checkpoint.txt if present
  int stop_after_trials = -1; // for tests: stop (as if killed) after this many trials of this run
  bool write_trials = true;
  std::string config_digest = "none";  // a checkpoint with another digest is not resumed
  // Polled after every trial (after its checkpoint): true stops the run
  // (SIGINT/SIGTERM in the CLI); rerunning resumes. Empty = never.
  std::function<bool()> stop_requested;
};

// FNV-1a 64-bit digest (hex) of a text, stable across builds.
std::string fnv1a_digest(const std::string& text);

// Runs trials until settings.trials; returns the final checkpoint.
IlcCheckpoint run_ilc(const FreemanContext& ctx, const DiscreteModel& design, const IlcRunOptions& options);

// The two halves of run_ilc, for a driver that runs the trials elsewhere
// (freeman_runs.h: several runs' trials at once, over threads or MPI ranks).
// Creates options.out_dir; the checkpoint there (options.resume) or trial 0.
// Throws BadInput for a checkpoint of another configuration.
IlcCheckpoint start_ilc(const FreemanContext& ctx, const IlcRunOptions& options);
// Trial c.next_trial's result r: its CSV (options.write_trials), the update
// of eq. (22), norms.csv and the checkpoint, all written atomically.
void record_ilc_trial(const Reference& ref, const IlcUpdate& update, const IlcRunOptions& options,
                      const TrialResult& r, IlcCheckpoint& c);

}  // namespace fesarm
