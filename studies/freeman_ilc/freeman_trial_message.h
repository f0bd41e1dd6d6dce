#pragma once
// One ILC trial's result as a job output of batch_evaluator.h (issue 27):
// what the ILC update and the trial CSV need, every double exactly, so a
// trial run on another MPI rank records the same bits as a local one.
#include <vector>

#include "studies/freeman_ilc/ilc_trial.h"

namespace fesarm {

// [rms_hand_error_mm, rms_thf_error_deg, samples flag, e_rad (N), then, if
// with_samples, t_s thu thf v excitation T_beta_Nm w_Nm hand_error_mm (N + 1 each)].
std::vector<double> encode(const TrialResult& r, bool with_samples);
// N: samples compared (Reference::N). Throws std::invalid_argument if the length is wrong.
TrialResult decode_trial_result(const std::vector<double>& data, int N);

}  // namespace fesarm
