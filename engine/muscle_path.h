#pragma once
// How a muscle's length depends on the skeleton's configuration.
#include <memory>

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

// Per-thread scratch of a MusclePathSet (lives in Data; copying a Data copies it).
class PathScratch {
 public:
  virtual ~PathScratch() = default;
  virtual std::unique_ptr<PathScratch> clone() const = 0;
};

// The paths of every muscle of a model at once, for arms whose muscles share
// one kinematics pass per posture (Holzbaur: bodies, wrap-object frames).
// Immutable; its mutable state lives in the PathScratch it makes. Each
// muscle's result equals its MusclePath's (model.path(i)); the set only
// shares the work. Optional (ModelSpec::path_set): without it the engine
// calls each muscle's path.
class MusclePathSet {
 public:
  virtual ~MusclePathSet() = default;
  virtual int num_muscles() const = 0;
  virtual std::unique_ptr<PathScratch> make_scratch() const = 0;
  // length_m (num_muscles) and moment_arm_m (num_muscles x nq, r = -dL/dq),
  // both sized by the caller.
  virtual void compute(const Eigen::VectorXd& q, PathScratch& scratch, Eigen::VectorXd& length_m,
                       Eigen::MatrixXd& moment_arm_m) const = 0;
};

// Owning handle of a PathScratch that copies deeply (so that Data stays copyable).
class PathScratchHandle {
 public:
  PathScratchHandle() = default;
  explicit PathScratchHandle(std::unique_ptr<PathScratch> p) : p_(std::move(p)) {}
  PathScratchHandle(const PathScratchHandle& o) : p_(o.p_ ? o.p_->clone() : nullptr) {}
  PathScratchHandle& operator=(const PathScratchHandle& o) {
    if (this != &o) p_ = o.p_ ? o.p_->clone() : nullptr;
    return *this;
  }
  PathScratchHandle(PathScratchHandle&&) = default;
  PathScratchHandle& operator=(PathScratchHandle&&) = default;
  PathScratch* get() const { return p_.get(); }

 private:
  std::unique_ptr<PathScratch> p_;
};

}  // namespace fesarm
