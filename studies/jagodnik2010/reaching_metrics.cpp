#include "studies/jagodnik2010/reaching_metrics.h"

#include <cmath>
#include <limits>

namespace fesarm {

namespace {
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
}

double ReachingMetrics::error_deg() const {
  return std::sqrt(squared_error_integral_deg2s / (num_joints * duration_s));  // eq. (5)
}

double ReachingMetrics::effort_N() const {
  return std::sqrt(squared_force_integral_N2s / (num_muscles * duration_s));  // eq. (6)
}

double ReachingMetrics::steady_state_error_deg() const {
  if (failed || steady_state_start_s < 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double span = duration_s - steady_state_start_s;
  if (span <= 0.0) return 0.0;
  return std::sqrt(steady_state_squared_error_integral_deg2s / (num_joints * span));
}

PooledCost pool(const ReachingMetrics* m, std::size_t n, double w) {
  double e = 0.0, f = 0.0, te = 0.0, tf = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e += m[i].squared_error_integral_deg2s;
    f += m[i].squared_force_integral_N2s;
    te += m[i].num_joints * m[i].duration_s;
    tf += m[i].num_muscles * m[i].duration_s;
  }
  PooledCost c;
  c.error_deg = std::sqrt(e / te);    // eq. (5)
  c.effort_N = std::sqrt(f / tf);     // eq. (6)
  c.cost = c.error_deg + w * c.effort_N;  // eq. (4)
  return c;
}

ReachingMetricsObserver::ReachingMetricsObserver(Eigen::VectorXd target_q_rad, double band_deg)
    : target_(std::move(target_q_rad)), band_deg_(band_deg) {
  m_.num_joints = static_cast<int>(target_.size());
}

void ReachingMetricsObserver::on_sample(double t, const ArmSystem& system, const double*) {
  const Data& d = system.data();
  m_.num_muscles = system.model().num_muscles();
  double e2 = 0.0;
  bool inside = true;
  for (Eigen::Index j = 0; j < target_.size(); ++j) {
    const double e = (d.q[j] - target_[j]) * kDegPerRad;
    e2 += e * e;
    if (std::fabs(e) > band_deg_) inside = false;
    if (j < 8) m_.final_error_deg[j] = std::fabs(e);
  }
  const double f2 = d.muscle_force_N.squaredNorm();
  if (have_prev_) {
    const double dt = t - prev_t_;
    m_.squared_error_integral_deg2s += 0.5 * dt * (e2 + prev_e2_);
    m_.squared_force_integral_N2s += 0.5 * dt * (f2 + prev_f2_);
    if (inside && prev_inside_) m_.steady_state_squared_error_integral_deg2s += 0.5 * dt * (e2 + prev_e2_);
  }
  if (inside && !(have_prev_ && prev_inside_)) {  // (re-)entered the band
    m_.steady_state_start_s = t;
    m_.steady_state_squared_error_integral_deg2s = 0.0;
  }
  if (!inside) m_.steady_state_start_s = -1.0;
  m_.duration_s = t;
  m_.failed = !inside;
  have_prev_ = true;
  prev_t_ = t;
  prev_e2_ = e2;
  prev_f2_ = f2;
  prev_inside_ = inside;
}

}  // namespace fesarm
