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
  const Eigen::Index n = target_.size();
  // eq. (3), Jagodnik 2010: u = G (s - s0), s0 = (targets, 0)
  out.excitation.noalias() = gains_.leftCols(n) * (in.q.head(n) - target_);
  out.excitation.noalias() += gains_.rightCols(n) * in.u.head(n);
  if (integral_gains_.cols() > 0)
    out.excitation.noalias() += integral_gains_ * Eigen::Map<const Eigen::VectorXd>(in.x, n);
  out.excitation = out.excitation.cwiseMax(0.0).cwiseMin(1.0);
}

void PDController::state_derivatives(const ControllerInput& in, double* xdot) const {
  for (Eigen::Index j = 0; j < integral_gains_.cols(); ++j) xdot[j] = in.q[j] - target_[j];
}

}  // namespace fesarm
