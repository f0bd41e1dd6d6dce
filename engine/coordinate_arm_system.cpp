#include "engine/coordinate_arm_system.h"

#include <stdexcept>

namespace fesarm {

CoordinateArmSystem::CoordinateArmSystem(ArmSystem& arm)
    : arm_(arm),
      nc_(arm.model().num_coordinates()),
      nq_(arm.model().nq()),
      nu_(arm.model().nu()),
      n_(0),
      n_rest_(arm.size() - arm.model().nq() - arm.model().nu()) {
  if (!arm.model().coordinate_map())
    throw std::invalid_argument("model '" + arm.model().name() + "' has no coordinate map to step");
  n_ = 2 * nc_ + n_rest_;
  c_.resize(nc_);
  cdot_.resize(nc_);
  q_.resize(nq_);
  u_.resize(nu_);
  y_arm_.resize(static_cast<std::size_t>(arm.size()));
  f_arm_.resize(static_cast<std::size_t>(arm.size()));
}

void CoordinateArmSystem::to_mobilities(const double* y, double* y_arm) {
  for (int i = 0; i < nc_; ++i) c_[i] = y[i], cdot_[i] = y[nc_ + i];
  arm_.model().coordinate_map()->mobilities(c_, cdot_, q_, u_);
  for (int i = 0; i < nq_; ++i) y_arm[i] = q_[i];
  for (int i = 0; i < nu_; ++i) y_arm[nq_ + i] = u_[i];
  for (int i = 0; i < n_rest_; ++i) y_arm[nq_ + nu_ + i] = y[2 * nc_ + i];
}

void CoordinateArmSystem::from_mobilities(double t, const double* y_arm, double* y) {
  arm_.evaluate_outputs(t, y_arm);
  const CoordinateValues& cv = arm_.data().coordinates;
  for (int i = 0; i < nc_; ++i) y[i] = cv.c[i], y[nc_ + i] = cv.cdot[i];
  for (int i = 0; i < n_rest_; ++i) y[2 * nc_ + i] = y_arm[nq_ + nu_ + i];
}

int CoordinateArmSystem::rhs(double t, const double* y, double* ydot) {
  to_mobilities(y, y_arm_.data());
  const int flag = arm_.rhs(t, y_arm_.data(), f_arm_.data());
  if (flag != 0) return flag;
  // c̈ = J u̇ + J̇u (coordinate_map.h); on the manifold this is the reduced
  // solve's c̈ (J N = I) up to round-off.
  const CoordinateValues& cv = arm_.data().coordinates;
  const double* udot = f_arm_.data() + nq_;
  for (int i = 0; i < nc_; ++i) {
    double s = cv.Jdot_u[i];
    for (int j = 0; j < nu_; ++j) s += cv.J(i, j) * udot[j];
    ydot[i] = y[nc_ + i];
    ydot[nc_ + i] = s;
  }
  for (int i = 0; i < n_rest_; ++i) ydot[2 * nc_ + i] = f_arm_[static_cast<std::size_t>(nq_ + nu_ + i)];
  return 0;
}

}  // namespace fesarm
