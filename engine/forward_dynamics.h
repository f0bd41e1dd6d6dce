#pragma once
// The forward pipeline as stage functions over (model, data), in order:
//   1. compute_muscle_paths        q, u            -> lengths, speeds, moment arms
//   2. compute_muscle_forces       muscle states   -> tendon forces
//   3. compute_generalized_forces  forces, friction, external -> tau
//   4. compute_accelerations       tau             -> qdot, udot (Simbody)
//   5. compute_muscle_derivatives  muscle states, excitations -> their derivatives
// The controller (controller.h) runs between 1 and 3 and fills
// data.excitation and data.external_tau_Nm.
#include "engine/data.h"

namespace fesarm {

void compute_muscle_paths(const Model& model, Data& data);
void compute_muscle_forces(const Model& model, const double* muscle_x, Data& data);
// Steps 2 and 5 in one call per muscle (MuscleModel::force_and_derivatives;
// the same values): the tendon forces into data and the derivatives into xdot.
void compute_muscle_forces_and_derivatives(const Model& model, const double* muscle_x, Data& data, double* xdot);
void compute_generalized_forces(const Model& model, Data& data);
void compute_accelerations(const Model& model, Data& data);
void compute_muscle_derivatives(const Model& model, const double* muscle_x, const Data& data,
                                double* muscle_xdot);
// Implicit residuals of the muscles (for IDA).
void compute_muscle_residuals(const Model& model, const double* muscle_x,
                              const double* muscle_xdot, const Data& data, double* r);

// Kinetic energy of the multibody (J) at data.q, data.u.
double kinetic_energy_J(const Model& model, Data& data);

}  // namespace fesarm
