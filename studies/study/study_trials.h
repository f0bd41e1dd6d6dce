#pragma once
// The movements of a scripted study: the arm of its config under a test's
// perturbation, one movement per task (each builds its own model, so that
// movements run in parallel: study_jobs.h).
#include <memory>
#include <string>
#include <vector>

#include "studies/study/cost_terms.h"
#include "studies/study/study_config.h"

namespace fesarm {

// The arm a test runs: the Jagodnik arm's options (one for every task, or
// one per task with per-trial random strengths), or the loaded Holzbaur arm.
struct PreparedArm {
  std::vector<Jagodnik2010ArmOptions> jagodnik;
  std::shared_ptr<const HolzbaurArm> holzbaur;
  // Built once (share_model) when one arm serves every task; null when each
  // task has an arm of its own (built per movement then). The model is
  // immutable and building is deterministic, so sharing it across movements
  // and threads gives the results of one build per movement, bit for bit.
  std::shared_ptr<const Model> model;
};

// Throws std::invalid_argument / OsimError if the perturbed arm cannot be built.
PreparedArm prepare_arm(const StudyArm& arm, const ArmPerturbation& perturbation, std::size_t tasks);

// Builds `prepared.model` if one arm serves every task (the Jagodnik arm
// without per-task strengths, or the Holzbaur arm); leaves it null otherwise.
void share_model(const StudyArm& arm, PreparedArm& prepared, const MuscleRegistry& registry);

// Settings of a test's movements (initial state).
TrialSettings trial_settings_for(const TrialSettings& base, const ArmPerturbation& perturbation);

// Movement i of `tasks` under gains G (muscles x 2 nq, or 3 nq for PID).
StudyTrial run_study_trial(const StudyArm& arm, const PreparedArm& prepared, const MuscleRegistry& registry,
                           const Eigen::MatrixXd& G, const StudyTask& task, std::size_t i,
                           const TrialSettings& settings, SampleObserver* extra = nullptr);
// Task `task` under G, its trajectory (the columns of `fesarm simulate`) written to `csv_path`.
void record_study_movement(const StudyArm& arm, const PreparedArm& prepared, const MuscleRegistry& registry,
                           const Eigen::MatrixXd& G, const StudyTask& task, const TrialSettings& settings,
                           const std::string& csv_path);

}  // namespace fesarm
