#pragma once
// A controller maps time, the sensed mechanical state and its own states to
// muscle excitations (and optionally generalized forces, e.g. a robot's
// assistance). Immutable: any memory (e.g. a PID integral) is a controller
// state, integrated with the rest of the system.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace fesarm {

struct ControllerInput {
  double time_s;
  const Eigen::VectorXd& q;   // the model's coordinates (rad; Model::coordinate_names())
  const Eigen::VectorXd& u;   // their rates (rad/s)
  const double* x;            // controller states (num_states())
  // The output interval k of simulate(): at a sample t_k, k (the interval it
  // opens); while integrating with IntegratorSettings::stop_at_outputs, the
  // interval being integrated, t in [t_k, t_k+1], so that an input sampled on
  // the output grid can use its segment k even at t_k+1 and has no kink
  // inside any step. -1 = not known (a controller takes it from time_s).
  long output_interval = -1;
};

struct ControllerOutput {
  Eigen::VectorXd& excitation;  // one per muscle; the controller writes all of them
  Eigen::VectorXd& tau_Nm;      // generalized forces on the coordinates; preset to zero
  // Acceleration-dependent force -K q̈ (e.g. a robot's rendered inertia K_M,
  // Freeman eq. (12)-(13)): the controller adds K (coordinates x
  // coordinates, preset to zero) and the engine solves for q̈ with it
  // (engine/added_inertia.h). Null where the caller cannot render it.
  Eigen::MatrixXd* added_inertia = nullptr;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual int num_states() const { return 0; }
  virtual std::vector<double> initial_states() const { return {}; }
  virtual void compute(const ControllerInput& in, ControllerOutput& out) const = 0;
  virtual void state_derivatives(const ControllerInput& in, double* xdot) const {}
};

}  // namespace fesarm
