#include "studies/study/study_jobs.h"

#include <stdexcept>
#include <string>

#include "studies/jagodnik2010/trial_message.h"

namespace fesarm {

static_assert(sizeof(ExtraMetrics) == 3 * sizeof(double), "ExtraMetrics changed: update study_jobs.cpp");

std::vector<double> encode(const StudyTrial& t) {
  std::vector<double> d = encode(t.outcome);
  d.push_back(t.extra.peak_activation);
  d.push_back(t.extra.time_in_band_s);
  d.push_back(t.extra.duration_s);
  return d;
}

StudyTrial decode_study_trial(const std::vector<double>& d) {
  if (d.size() < 3) throw std::invalid_argument("study trial: too short");
  StudyTrial t;
  t.outcome = decode_trial_outcome(std::vector<double>(d.begin(), d.end() - 3));
  t.extra.peak_activation = d[d.size() - 3];
  t.extra.time_in_band_s = d[d.size() - 2];
  t.extra.duration_s = d[d.size() - 1];
  return t;
}

StudyJobs::StudyJobs(const StudyConfig& cfg, const MuscleRegistry& registry) : cfg_(cfg), reg_(registry) {
  arms_.push_back(prepare_arm(cfg.arm, ArmPerturbation{}, cfg.training.size()));
  settings_.push_back(cfg.trial);
  for (const StudyTest& t : cfg.tests) {
    arms_.push_back(prepare_arm(cfg.arm, t.perturbation, t.tasks.size()));
    settings_.push_back(trial_settings_for(cfg.trial, t.perturbation));
  }
  // One build per arm instead of one per movement (~0.7 ms of a ~3.4 ms
  // Jagodnik movement, bench/RESULTS.md issue 26).
  for (PreparedArm& a : arms_) share_model(cfg.arm, a, registry);
}

const std::vector<StudyTask>& StudyJobs::tasks(int set) const {
  return set == 0 ? cfg_.training : cfg_.tests.at(static_cast<std::size_t>(set - 1)).tasks;
}

JobOutput StudyJobs::operator()(const JobInput& input) const {
  const TrialRequest r = decode_trial_request(input);
  if (r.test < 0 || static_cast<std::size_t>(r.test) >= sets() || r.task >= tasks(r.test).size())
    throw std::invalid_argument("trial request for task set " + std::to_string(r.test) + " task " +
                                std::to_string(r.task) + ": no such trial");
  return encode(run_study_trial(cfg_.arm, arm(r.test), reg_, r.gains, tasks(r.test)[r.task], r.task,
                                settings(r.test)));
}

std::vector<std::vector<StudyTrial>> run_study_jobs(BatchEvaluator& evaluator, const StudyJobs& jobs, int set,
                                                    const std::vector<Eigen::MatrixXd>& Gs) {
  const std::size_t n = jobs.tasks(set).size();
  std::vector<JobInput> inputs;
  inputs.reserve(Gs.size() * n);
  for (const Eigen::MatrixXd& G : Gs)
    for (std::size_t i = 0; i < n; ++i) inputs.push_back(encode(TrialRequest{set, i, G}));
  const std::vector<JobOutput> outputs = evaluator.map(inputs);
  std::vector<std::vector<StudyTrial>> out(Gs.size());
  for (std::size_t g = 0; g < Gs.size(); ++g)
    for (std::size_t i = 0; i < n; ++i) out[g].push_back(decode_study_trial(outputs[g * n + i]));
  return out;
}

}  // namespace fesarm
