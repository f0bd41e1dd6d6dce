#pragma once
// The arm (model + controller) as an OdeProblem for the integrators.
// State vector layout:  y = [ q (nq) | u (nu) | muscle states | controller states ],
// q, u Simbody's mobilities. Controllers see the model's coordinates
// (coordinate_map.h; the mobilities themselves for trees). Models with
// constraints are projected onto the constraint manifold after each step
// (project(); Simbody's projectQ/projectU, CVODE's projection interface).
#include <vector>

#include "engine/controller.h"
#include "engine/data.h"
#include "engine/integrator.h"

namespace fesarm {

class ArmSystem final : public OdeProblem {
 public:
  ArmSystem(const Model& model, const Controller& controller);

  int size() const override { return n_; }
  int rhs(double t, const double* y, double* ydot) override;
  int residual(double t, const double* y, const double* yp, double* r) override;
  bool has_projection() const override;
  int project(double t, const double* y, double* correction, double* error_estimate) override;

  // The structured Jacobian (engine/arm_system_jacobian.cpp) for pin trees
  // without constraints or stick-slip friction: difference quotients of the
  // whole right-hand side only in the skeleton's and the controller's
  // states; a muscle's states move only its own derivatives and, through its
  // force, udot = M^-1 (R^T F + ...), so their columns come from that muscle
  // alone and M^-1 R^T.
  bool has_jacobian() const override;
  int jacobian(double t, const double* y, const double* fy, const double* increment, double* J,
               long* rhs_calls) override;
  // One block per muscle (its states): muscles couple only through q, u
  // and the controller's states.
  std::vector<std::pair<int, int>> jacobian_blocks() const override;

  // Stick-slip friction events (engine/stick_slip_friction.h): one switching
  // function per joint when the model has stick-slip friction, else none.
  int num_events() const override { return model_.has_stick_slip_friction() ? nu_ : 0; }
  void event_functions(double t, const double* y, double* g) override;
  void begin_events(double t0, const double* y0) override;
  void on_events(double t, double* y, const int* which) override;

  // Fill data() at (t, y) up to the muscle forces and controller outputs,
  // without the Simbody acceleration stage (for recording samples).
  void evaluate_outputs(double t, const double* y);
  const Data& data() const { return data_; }
  Data& data() { return data_; }

  // The output interval handed to the controller (ControllerInput::output_interval; simulate() sets it).
  void set_output_interval(long k) { output_interval_ = k; }

  int muscle_offset() const { return nq_ + nu_; }
  int controller_offset() const { return nq_ + nu_ + model_.num_muscle_states(); }
  const Model& model() const { return model_; }

 private:
  // paths, coordinates, controller and (with_forces) the muscle forces
  void front_stages(double t, const double* y, bool with_forces = true);
  // The modes of the joints at rest (stuck, or sliding either way), chosen
  // together so that Coulomb's law with stiction holds for all of them.
  // Joints in must_slide are not offered the held mode.
  void resolve_modes_at_rest(double t, const double* y, const std::vector<int>& at_rest,
                             const std::vector<int>& must_slide);
  const Model& model_;
  const Controller& controller_;
  Data data_;
  int nq_, nu_, n_;
  std::vector<double> scratch_;  // size n_, for the residual form
  std::vector<double> jac_y_, jac_f_;  // size n_, the perturbed state and its right-hand side
  // (t, y) of the last complete rhs() while data_ still holds it (the
  // Jacobian then needs no evaluation of its own at y; CVODE evaluates f at
  // the predicted state just before asking for one).
  std::vector<double> last_rhs_y_;
  double last_rhs_t_ = 0.0;
  bool data_at_last_rhs_ = false;
  long output_interval_ = -1;
};

}  // namespace fesarm
