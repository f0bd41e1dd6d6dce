#pragma once
// Every movement of a scripted study as a job of batch_evaluator.h, so that
// a study spreads over the threads of one process or the ranks of an MPI
// job (process_group.h) with the same bits: task set 0 is the training
// tasks on the unperturbed arm, set k >= 1 is test k - 1 (StudyConfig::tests)
// on its perturbed arm. A job is (set, task, gain matrix) in, a StudyTrial
// out (trial_message.h plus the three ExtraMetrics), exactly. Built from the
// StudyConfig alone, identically on every rank.
#include <cstddef>
#include <vector>

#include "optimisation/batch_evaluator.h"
#include "studies/study/study_trials.h"

namespace fesarm {

std::vector<double> encode(const StudyTrial& trial);
StudyTrial decode_study_trial(const std::vector<double>& data);  // throws std::invalid_argument

class StudyJobs {
 public:
  // Throws as prepare_arm() if a test's arm cannot be built.
  StudyJobs(const StudyConfig& cfg, const MuscleRegistry& registry);
  // A TrialRequest in (trial_message.h; its `test` is the task set), a StudyTrial out.
  JobOutput operator()(const JobInput& input) const;

  std::size_t sets() const { return arms_.size(); }
  const std::vector<StudyTask>& tasks(int set) const;
  const PreparedArm& arm(int set) const { return arms_.at(static_cast<std::size_t>(set)); }
  const TrialSettings& settings(int set) const { return settings_.at(static_cast<std::size_t>(set)); }

 private:
  const StudyConfig& cfg_;
  const MuscleRegistry& reg_;
  std::vector<PreparedArm> arms_;
  std::vector<TrialSettings> settings_;
};

// The movements of task set `set` under each gain matrix (every task of the
// set), over every worker of `evaluator`; out[g][i] is task i under Gs[g].
std::vector<std::vector<StudyTrial>> run_study_jobs(BatchEvaluator& evaluator, const StudyJobs& jobs, int set,
                                                    const std::vector<Eigen::MatrixXd>& Gs);

}  // namespace fesarm
