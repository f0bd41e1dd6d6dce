#pragma once
// Performance measures of one reaching movement, Jagodnik 2010 §2.2-2.3:
// eq. (5) error (deg), eq. (6) effort (N), the steady-state (SS) error and the
// failed flag. Computed online from the output samples (trapezoid rule on the
// output grid), with the raw integrals kept so that several movements can be
// pooled exactly as eq. (5)-(6) pool their N_m movements.
#include <Eigen/Core>

#include "engine/simulate.h"

namespace fesarm {

struct ReachingMetrics {
  double duration_s = 0.0;
  double squared_error_integral_deg2s = 0.0;   // sum_j int (phi_j - target_j)^2 dt
  double squared_force_integral_N2s = 0.0;     // sum_m int F_m^2 dt
  int num_joints = 0;
  int num_muscles = 0;
  bool failed = false;              // a joint not within the band at the end
  double steady_state_start_s = -1.0;  // when both joints enter the band and stay; -1 if never
  double steady_state_squared_error_integral_deg2s = 0.0;
  double final_error_deg[8] = {0};  // |phi_j - target_j| at the end, per joint

  double error_deg() const;   // eq. (5) with N_m = 1
  double effort_N() const;    // eq. (6) with N_m = 1
  // SS error: eq. (5) integrated from steady_state_start_s, normalised by the
  // duration of the steady phase (the paper does not say; documented choice).
  // NaN for failed movements.
  double steady_state_error_deg() const;
};

// Eq. (4)-(6) over several movements: f = f_error + W f_effort.
struct PooledCost {
  double error_deg;
  double effort_N;
  double cost;
};
PooledCost pool(const ReachingMetrics* movements, std::size_t n, double effort_weight_per_N);

class ReachingMetricsObserver final : public SampleObserver {
 public:
  ReachingMetricsObserver(Eigen::VectorXd target_q_rad, double success_band_deg = 5.0);
  void on_sample(double t, const ArmSystem& system, const double* y) override;
  const ReachingMetrics& metrics() const { return m_; }

 private:
  Eigen::VectorXd target_;
  double band_deg_;
  ReachingMetrics m_;
  bool have_prev_ = false;
  double prev_t_ = 0.0, prev_e2_ = 0.0, prev_f2_ = 0.0;
  bool prev_inside_ = false;
};

}  // namespace fesarm
