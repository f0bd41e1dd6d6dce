#pragma once
// Proportional-derivative muscle-stimulation controller, eq. (3), Jagodnik
// 2010: u = clip(G (s - s0), 0, 1), s = (phi, phidot) in rad and rad/s,
// s0 = (phi_target, 0). G is (muscles x 2 nq). With `integral_gains` set it
// becomes the PID variant of the Discussion: u += Gi * int(phi - phi_target).
#include <Eigen/Core>

#include "engine/controller.h"

namespace fesarm {

class PDController final : public Controller {
 public:
  PDController(Eigen::MatrixXd gains, Eigen::VectorXd target_q_rad);
  // PID: integral gains (muscles x nq) on the angle error integral (rad s).
  PDController(Eigen::MatrixXd gains, Eigen::MatrixXd integral_gains, Eigen::VectorXd target_q_rad);

  int num_states() const override { return static_cast<int>(integral_gains_.cols()); }
  std::vector<double> initial_states() const override;
  void compute(const ControllerInput& in, ControllerOutput& out) const override;
  void state_derivatives(const ControllerInput& in, double* xdot) const override;

  const Eigen::MatrixXd& gains() const { return gains_; }
  const Eigen::VectorXd& target_q_rad() const { return target_; }

 private:
  Eigen::MatrixXd gains_;
  Eigen::MatrixXd integral_gains_;  // empty (0 columns) for PD
  Eigen::VectorXd target_;
};

}  // namespace fesarm
