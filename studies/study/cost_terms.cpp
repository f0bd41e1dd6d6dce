#include "studies/study/cost_terms.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fesarm {

namespace {
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
}

ExtraMetricsObserver::ExtraMetricsObserver(Eigen::VectorXd target_q_rad, double band_deg)
    : target_(std::move(target_q_rad)), band_deg_(band_deg) {}

void ExtraMetricsObserver::on_sample(double t, const ArmSystem& system, const double* y) {
  const Data& d = system.data();
  const Model& model = system.model();
  for (int i = 0; i < model.num_muscles(); ++i) {
    const double a = model.muscle(i).activation_output(y + system.muscle_offset() + model.muscle_state_offset(i),
                                                       {d.muscle_length_m[i], d.muscle_speed_mps[i]});
    m_.peak_activation = std::max(m_.peak_activation, a);
  }
  bool inside = true;
  for (Eigen::Index j = 0; j < target_.size(); ++j)
    if (std::fabs((d.q[j] - target_[j]) * kDegPerRad) > band_deg_) inside = false;
  if (have_prev_ && inside && prev_inside_) m_.time_in_band_s += t - prev_t_;
  m_.duration_s = t;
  have_prev_ = true;
  prev_inside_ = inside;
  prev_t_ = t;
}

std::map<std::string, double> cost_terms(const std::vector<StudyTrial>& trials, const Table4Reading& reading) {
  std::vector<ReachingMetrics> m;
  for (const StudyTrial& t : trials) m.push_back(t.outcome.metrics);
  const PooledCost pooled = pool(m.data(), m.size(), 0.0);  // eq. (5), (6)
  std::map<std::string, double> out{{"error_deg", pooled.error_deg}, {"effort_N", pooled.effort_N}};
  double ss = 0.0, fin = 0.0, peak = 0.0, band = 0.0;
  for (const StudyTrial& t : trials) {
    const ReachingMetrics& r = t.outcome.metrics;
    const double s = r.steady_state_error_deg(reading);
    ss += std::isfinite(s) ? s : r.error_deg();
    double e2 = 0.0;
    const int nj = std::min(r.num_joints, 8);
    for (int j = 0; j < nj; ++j) e2 += r.final_error_deg[j] * r.final_error_deg[j];
    fin += nj ? std::sqrt(e2 / nj) : 0.0;
    peak += t.extra.peak_activation;
    band += t.extra.duration_s > 0.0 ? t.extra.time_in_band_s / t.extra.duration_s : 0.0;
  }
  const double n = trials.empty() ? 1.0 : static_cast<double>(trials.size());
  out["steady_state_error_deg"] = ss / n;
  out["final_error_deg"] = fin / n;
  out["peak_activation"] = peak / n;
  out["time_in_band"] = band / n;
  return out;
}

double weighted_cost(const std::vector<StudyTrial>& trials, const std::map<std::string, double>& weights,
                     const Table4Reading& reading) {
  for (const StudyTrial& t : trials)
    if (!t.outcome.integrated) return std::numeric_limits<double>::infinity();
  const auto terms = cost_terms(trials, reading);
  double f = 0.0;
  for (const char* name : kCostTermNames)
    if (const auto w = weights.find(name); w != weights.end()) f += w->second * terms.at(name);  // eq. (4) generalised
  return f;
}

}  // namespace fesarm
