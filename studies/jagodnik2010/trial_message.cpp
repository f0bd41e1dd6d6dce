#include "studies/jagodnik2010/trial_message.h"

#include <stdexcept>
#include <string>

namespace fesarm {

// A new field of ReachingMetrics must be added to encode/decode below.
static_assert(sizeof(ReachingMetrics) == 264, "ReachingMetrics changed: update trial_message.cpp");

namespace {
constexpr std::size_t kOutcomeSize = 42;
}

std::vector<double> encode(const TrialRequest& r) {
  std::vector<double> d{static_cast<double>(r.test), static_cast<double>(r.task),
                        static_cast<double>(r.gains.rows()), static_cast<double>(r.gains.cols())};
  d.insert(d.end(), r.gains.data(), r.gains.data() + r.gains.size());
  return d;
}

TrialRequest decode_trial_request(const std::vector<double>& d) {
  if (d.size() < 4) throw std::invalid_argument("trial request: too short");
  TrialRequest r;
  r.test = static_cast<int>(d[0]);
  r.task = static_cast<std::size_t>(d[1]);
  const auto rows = static_cast<Eigen::Index>(d[2]), cols = static_cast<Eigen::Index>(d[3]);
  if (rows < 0 || cols < 0 || d.size() != 4 + static_cast<std::size_t>(rows * cols))
    throw std::invalid_argument("trial request: " + std::to_string(d.size()) + " values for a " +
                                std::to_string(rows) + "x" + std::to_string(cols) + " gain matrix");
  r.gains = Eigen::Map<const Eigen::MatrixXd>(d.data() + 4, rows, cols);
  return r;
}

std::size_t trial_request_kind(const std::vector<double>& d) {
  if (d.size() < 2 || !(d[0] >= 0.0 && d[0] < 4294967296.0) || !(d[1] >= 0.0 && d[1] < 4294967296.0)) return 0;
  return (static_cast<std::size_t>(d[0]) << 32) | static_cast<std::size_t>(d[1]);
}

std::vector<double> encode(const TrialOutcome& o) {
  const ReachingMetrics& m = o.metrics;
  std::vector<double> d;
  d.reserve(kOutcomeSize);
  d.push_back(o.integrated ? 1.0 : 0.0);
  d.push_back(m.duration_s);
  d.push_back(m.squared_error_integral_deg2s);
  d.push_back(m.squared_force_integral_N2s);
  d.push_back(m.num_joints);
  d.push_back(m.num_muscles);
  d.push_back(m.failed ? 1.0 : 0.0);
  d.push_back(m.steady_state_start_s);
  d.push_back(m.steady_state_squared_error_integral_deg2s);
  d.push_back(m.first_entry_s);
  for (int j = 0; j < 8; ++j) {
    d.push_back(m.final_error_deg[j]);
    d.push_back(m.last_entry_joint_integral_deg2s[j]);
    d.push_back(m.first_entry_joint_integral_deg2s[j]);
    d.push_back(m.joint_ever_within[j] ? 1.0 : 0.0);
  }
  return d;
}

TrialOutcome decode_trial_outcome(const std::vector<double>& d) {
  if (d.size() != kOutcomeSize)
    throw std::invalid_argument("trial outcome: " + std::to_string(d.size()) + " values, expected " +
                                std::to_string(kOutcomeSize));
  TrialOutcome o;
  ReachingMetrics& m = o.metrics;
  std::size_t p = 0;
  o.integrated = d[p++] != 0.0;
  if (!o.integrated) o.error = "integration failed (the integrator's message stays with the rank that ran it)";
  m.duration_s = d[p++];
  m.squared_error_integral_deg2s = d[p++];
  m.squared_force_integral_N2s = d[p++];
  m.num_joints = static_cast<int>(d[p++]);
  m.num_muscles = static_cast<int>(d[p++]);
  m.failed = d[p++] != 0.0;
  m.steady_state_start_s = d[p++];
  m.steady_state_squared_error_integral_deg2s = d[p++];
  m.first_entry_s = d[p++];
  for (int j = 0; j < 8; ++j) {
    m.final_error_deg[j] = d[p++];
    m.last_entry_joint_integral_deg2s[j] = d[p++];
    m.first_entry_joint_integral_deg2s[j] = d[p++];
    m.joint_ever_within[j] = d[p++] != 0.0;
  }
  return o;
}

}  // namespace fesarm
