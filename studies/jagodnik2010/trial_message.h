#pragma once
// A reaching trial as a job of batch_evaluator.h: the trial's definition as
// doubles (which test, which task, the gain matrix) and its outcome as
// doubles, exactly (every field; ints and bools are exact in a double).
// The same encoding on every rank, so a cost pooled from trials run on
// other ranks is bit-identical to one pooled from local trials.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "studies/jagodnik2010/trial_evaluation.h"

namespace fesarm {

struct TrialRequest {
  int test = 0;            // 0: the 12 training tasks; 1..: a test of Table 4 (study.cpp numbers them)
  std::size_t task = 0;    // index into that test's tasks
  Eigen::MatrixXd gains;   // 6x4 PD or 6x6 PID
};
std::vector<double> encode(const TrialRequest& request);
TrialRequest decode_trial_request(const std::vector<double>& data);  // throws std::invalid_argument
// The movement an encoded request asks for, (test, task) as one number,
// without decoding the gains: requests of one kind cost about the same
// (batch_evaluator.h's JobKey). 0 for a malformed request (decode rejects it).
std::size_t trial_request_kind(const std::vector<double>& data);

// The error text of a failed integration is not carried (no output uses it).
std::vector<double> encode(const TrialOutcome& outcome);
TrialOutcome decode_trial_outcome(const std::vector<double>& data);  // throws std::invalid_argument

}  // namespace fesarm
