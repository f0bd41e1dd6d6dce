#include "engine/pd_controller.h"

#include <stdexcept>

namespace fesarm {

PDController::PDController(Eigen::MatrixXd gains, Eigen::VectorXd target_q_rad)
    : PDController(std::move(gains), Eigen::MatrixXd(), std::move(target_q_rad)) {}

PDController::PDController(Eigen::MatrixXd gains, Eigen::MatrixXd integral_gains,
                           Eigen::VectorXd target_q_rad)
    : gains_(std::move(gains)), integral_gains_(std::move(integral_gains)), target_(std::move(target_q_rad)) {
  if (gains_.cols() != 2 * target_.size())
    throw std::invalid_argument("PD gain matrix needs 2 columns per joint (angle, velocity)");
  if (integral_gains_.size() != 0 &&
      (integral_gains_.rows() != gains_.rows() || integral_gains_.cols() != target_.size()))
    throw std::invalid_argument("PID integral gains need one column per joint and one row per muscle");
  if (!gains_.allFinite() || !target_.allFinite() || !integral_gains_.allFinite())
    throw std::invalid_argument("PD gains and targets must be finite");
}

std::vector<double> PDController::initial_states() const {
  return std::vector<double>(static_cast<std::size_t>(integral_gains_.cols()), 0.0);
}

void PDController::compute(const ControllerInput& in, ControllerOutput& out) const {
  const Eigen::Index n = target_.size(), m = gains_.rows();
  const bool integral = integral_gains_.cols() > 0;
  // eq. (3), Jagodnik 2010: u = G (s - s0), s0 = (targets, 0). Loops rather
  // than Eigen products: the product of a matrix with an expression
  // (q - target) evaluates it into a heap temporary on every call. Local
  // pointers: the stores to the excitation could alias the members, which
  // the compiler would reload after every store otherwise.
  const double* __restrict G = gains_.data();
  const double* __restrict K = integral_gains_.data();
  const double* __restrict q = in.q.data();
  const double* __restrict u = in.u.data();
  const double* __restrict target = target_.data();
  const double* __restrict x = in.x;
  double* __restrict excitation = out.excitation.data();
  for (Eigen::Index i = 0; i < m; ++i) {
    double e = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) e += G[i + m * j] * (q[j] - target[j]);
    double d = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) d += G[i + m * (n + j)] * u[j];
    e += d;
    if (integral) {
      double xi = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) xi += K[i + integral_gains_.rows() * j] * x[j];
      e += xi;
    }
    excitation[i] = e < 0.0 ? 0.0 : (e > 1.0 ? 1.0 : e);  // cwiseMax(0).cwiseMin(1)
  }
}

void PDController::state_derivatives(const ControllerInput& in, double* xdot) const {
  for (Eigen::Index j = 0; j < integral_gains_.cols(); ++j) xdot[j] = in.q[j] - target_[j];
}

}  // namespace fesarm
