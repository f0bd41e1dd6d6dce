#include "engine/arm_system.h"

#include <vector>

#include "engine/added_inertia.h"
#include "engine/constraint_projection.h"
#include "engine/forward_dynamics.h"
#include "engine/model_coordinates.h"
#include "engine/reduced_dynamics.h"
#include "engine/stick_slip_friction.h"

namespace fesarm {

ArmSystem::ArmSystem(const Model& model, const Controller& controller)
    : model_(model),
      controller_(controller),
      data_(make_data(model)),
      nq_(model.nq()),
      nu_(model.nu()),
      n_(model.nq() + model.nu() + model.num_muscle_states() + controller.num_states()),
      scratch_(static_cast<std::size_t>(n_)),
      jac_y_(static_cast<std::size_t>(n_)),
      jac_f_(static_cast<std::size_t>(n_)),
      last_rhs_y_(static_cast<std::size_t>(n_)) {}

void ArmSystem::front_stages(double t, const double* y, bool with_forces) {
  data_at_last_rhs_ = false;
  data_.time_s = t;
  for (int i = 0; i < nq_; ++i) data_.q[i] = y[i];
  for (int i = 0; i < nu_; ++i) data_.u[i] = y[nq_ + i];
  compute_muscle_paths(model_, data_);
  compute_coordinates(model_, data_);
  data_.coordinate_tau_Nm.setZero();
  data_.added_inertia.setZero();
  ControllerInput in{t, data_.coordinates.c, data_.coordinates.cdot, y + controller_offset(), output_interval_};
  ControllerOutput out{data_.excitation, data_.coordinate_tau_Nm, &data_.added_inertia};
  controller_.compute(in, out);
  map_coordinate_forces(model_, data_);
  if (with_forces) compute_muscle_forces(model_, y + muscle_offset(), data_);
}

void ArmSystem::evaluate_outputs(double t, const double* y) { front_stages(t, y); }

int ArmSystem::rhs(double t, const double* y, double* ydot) {
  front_stages(t, y, false);
  // The muscles' forces and their own derivatives in one call each (before
  // the skeleton, which needs the forces; nothing below changes their inputs).
  compute_muscle_forces_and_derivatives(model_, y + muscle_offset(), data_, ydot + muscle_offset());
  compute_generalized_forces(model_, data_);
  if (model_.reduced_tree()) {
    reduced_accelerations(model_, data_);  // rendered inertia included
  } else {
    if (model_.has_stick_slip_friction())
      compute_accelerations_with_stiction(model_, data_);
    else
      compute_accelerations(model_, data_);
    if (has_added_inertia(data_)) apply_added_inertia(model_, data_);
  }
  for (int i = 0; i < nq_; ++i) ydot[i] = data_.qdot[i];
  for (int i = 0; i < nu_; ++i) ydot[nq_ + i] = data_.udot[i];
  if (controller_.num_states() > 0) {
    ControllerInput in{t, data_.coordinates.c, data_.coordinates.cdot, y + controller_offset(), output_interval_};
    controller_.state_derivatives(in, ydot + controller_offset());
  }
  for (int i = 0; i < n_; ++i) last_rhs_y_[static_cast<std::size_t>(i)] = y[i];
  last_rhs_t_ = t;
  data_at_last_rhs_ = true;
  return 0;
}

bool ArmSystem::has_projection() const { return model_.has_constraints(); }

int ArmSystem::project(double t, const double* y, double* correction, double* error_estimate) {
  for (int i = nq_ + nu_; i < n_; ++i) correction[i] = 0.0;  // muscles and controller: unconstrained
  return project_onto_constraints(model_, data_.state, t, y, correction, error_estimate);
}

int ArmSystem::residual(double t, const double* y, const double* yp, double* r) {
  // Mechanics and controller: explicit part r = yp - f; muscles: their own
  // implicit residual (for the Hill model: the force balance itself).
  double* f = scratch_.data();
  rhs(t, y, f);
  for (int i = 0; i < n_; ++i) r[i] = yp[i] - f[i];
  compute_muscle_residuals(model_, y + muscle_offset(), yp + muscle_offset(), data_,
                           r + muscle_offset());
  return 0;
}

void ArmSystem::event_functions(double t, const double* y, double* g) {
  rhs(t, y, scratch_.data());  // fills the holding torques of the stuck joints
  stick_slip_switch(model_, data_, g);
}

void ArmSystem::begin_events(double t0, const double* y0) {
  std::vector<int> at_rest;
  for (int j = 0; j < nu_; ++j) {
    const JointFriction& f = model_.friction()[static_cast<std::size_t>(j)];
    if (f.law != FrictionLaw::stick_slip || !(f.torque_Nm > 0.0)) continue;
    const double u = y0[nq_ + j];
    data_.friction_mode[j] = u > 0.0 ? 1 : (u < 0.0 ? -1 : 0);
    if (u == 0.0) at_rest.push_back(j);
  }
  resolve_modes_at_rest(t0, y0, at_rest, {});
}

void ArmSystem::on_events(double t, double* y, const int* which) {
  // Joints at rest now: those held, and the sliding ones that came to rest
  // (their speed set to exactly zero). The others keep sliding.
  std::vector<int> at_rest;
  for (int j = 0; j < nu_; ++j) {
    const JointFriction& f = model_.friction()[static_cast<std::size_t>(j)];
    if (f.law != FrictionLaw::stick_slip || !(f.torque_Nm > 0.0)) continue;
    if (data_.friction_mode[j] == 0 || which[j] != 0) {
      y[nq_ + j] = 0.0;
      at_rest.push_back(j);
    }
  }
  // A held joint whose switching function fired (holding torque at the
  // static level) slides off: it is not offered the held mode again.
  std::vector<int> must_slide;
  for (int j : at_rest)
    if (which[j] != 0 && data_.friction_mode[j] == 0) {
      rhs(t, y, scratch_.data());
      data_.friction_mode[j] = data_.friction_tau_Nm[j] > 0.0 ? -1 : 1;
      must_slide.push_back(j);
    }
  resolve_modes_at_rest(t, y, at_rest, must_slide);
}

void ArmSystem::resolve_modes_at_rest(double t, const double* y, const std::vector<int>& at_rest,
                                      const std::vector<int>& must_slide) {
  // The joints at rest are coupled through the mass matrix, so their modes
  // are chosen together: the first combination (fewest sliding joints first)
  // in which every held joint needs at most the static level and every
  // joint set sliding accelerates in its sliding direction (Coulomb's law
  // with stiction as a complementarity condition). 3^k combinations for k
  // joints at rest; beyond 6, or if none is consistent, the modes set by
  // the caller stay.
  const int k = static_cast<int>(at_rest.size());
  if (k == 0 || k > 6) return;
  const Eigen::VectorXi fallback = data_.friction_mode;
  int combos = 1;
  for (int i = 0; i < k; ++i) combos *= 3;
  for (int sliding = 0; sliding <= k; ++sliding)
    for (int c = 0; c < combos; ++c) {
      int code = c, n_sliding = 0;
      for (int i = 0; i < k; ++i, code /= 3) {
        const int mode = code % 3 == 0 ? 0 : (code % 3 == 1 ? 1 : -1);
        data_.friction_mode[at_rest[static_cast<std::size_t>(i)]] = mode;
        n_sliding += mode != 0;
      }
      bool allowed = n_sliding == sliding;
      for (int j : must_slide) allowed = allowed && data_.friction_mode[j] != 0;
      if (!allowed) continue;
      rhs(t, y, scratch_.data());
      bool consistent = true;
      for (int j : at_rest) {
        const double T = model_.friction()[static_cast<std::size_t>(j)].torque_Nm;
        const int m = data_.friction_mode[j];
        if (m == 0 ? next_friction_mode(data_.friction_tau_Nm[j], T) != 0 : data_.udot[j] * m <= 0.0)
          consistent = false;
      }
      if (consistent) return;
    }
  data_.friction_mode = fallback;
}

}  // namespace fesarm
