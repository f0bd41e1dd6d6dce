#pragma once
// The arm stepped in its coordinates (issue 26): for a model with a
// CoordinateMap (coordinate_map.h), e.g. the constrained Freeman arm, the
// state is
//   y = [ c (nc) | ċ (nc) | muscle states | controller states ]
// instead of ArmSystem's mobilities [q | u | ...]. Each right-hand side maps
// (c, ċ) onto the constraint manifold (CoordinateMap::mobilities), evaluates
// the ArmSystem there and returns c̈ = J u̇ + J̇u. The state never leaves the
// manifold, so nothing is projected (no Simbody realize() per step), and the
// system has no constraint: any integrator steps it, explicit ones included.
#include <vector>

#include <Eigen/Core>

#include "engine/arm_system.h"

namespace fesarm {

class CoordinateArmSystem final : public OdeProblem {
 public:
  // arm.model() must have a coordinate map (throws std::invalid_argument).
  explicit CoordinateArmSystem(ArmSystem& arm);

  int size() const override { return n_; }
  int rhs(double t, const double* y, double* ydot) override;

  // y (this layout) -> the arm's state vector y_arm (size arm.size()), on the manifold.
  void to_mobilities(const double* y, double* y_arm);
  // The arm's state vector -> y (c, ċ from the coordinate map at q, u).
  void from_mobilities(double t, const double* y_arm, double* y);
  ArmSystem& arm() { return arm_; }

 private:
  ArmSystem& arm_;
  int nc_, nq_, nu_, n_, n_rest_;  // n_rest_: muscle + controller states
  Eigen::VectorXd c_, cdot_, q_, u_;
  std::vector<double> y_arm_, f_arm_;
};

}  // namespace fesarm
