#pragma once
// How a muscle's length depends on the skeleton's configuration.
#include <Eigen/Core>

namespace fesarm {

class MusclePath {
 public:
  virtual ~MusclePath() = default;
  // Muscle-tendon length (m) and moment arms r_j = -dL/dq_j (m, or m/rad)
  // for every generalized coordinate (moment_arms_m has nq entries).
  virtual void compute(const Eigen::VectorXd& q, double& length_m,
                       double* moment_arms_m) const = 0;
};

// Constant moment arms: L = a0 - sum_j d_j q_j  (eq. (2), Jagodnik 2010).
class ConstantMomentArmPath final : public MusclePath {
 public:
  ConstantMomentArmPath(double length_at_zero_m, Eigen::VectorXd moment_arms_m)
      : a0_m_(length_at_zero_m), d_m_(std::move(moment_arms_m)) {}
  void compute(const Eigen::VectorXd& q, double& length_m, double* r) const override {
    length_m = a0_m_ - d_m_.dot(q);
    for (Eigen::Index j = 0; j < d_m_.size(); ++j) r[j] = d_m_[j];
  }
  double length_at_zero_m() const { return a0_m_; }
  const Eigen::VectorXd& moment_arms_m() const { return d_m_; }

 private:
  double a0_m_;
  Eigen::VectorXd d_m_;
};

}  // namespace fesarm
