#pragma once
// Mutable per-evaluation quantities of a Model (MuJoCo's mjData): the Simbody
// state and every scratch vector of the forward pipeline, allocated once in
// make_data() so that the hot loop does not allocate. One Data per thread.
#include <Eigen/Core>

#include "engine/model.h"

namespace fesarm {

struct Data {
  S::State state;                   // Simbody state (q, u and caches)
  double time_s = 0.0;
  Eigen::VectorXd q, u;             // mobilities: generalized coordinates / speeds
  // The model's coordinates (coordinate_map.h; a copy of q, u without a map)
  // with J, J̇u; the controller's generalized forces and rendered inertia act on them.
  CoordinateValues coordinates;
  Eigen::VectorXd coordinate_tau_Nm;     // controller forces on the coordinates (nc)
  Eigen::MatrixXd added_inertia;         // K (nc x nc): the force -K c̈ (added_inertia.h)
  Eigen::VectorXd muscle_length_m;  // per muscle
  Eigen::VectorXd muscle_speed_mps; // dLm/dt
  Eigen::MatrixXd moment_arm_m;     // muscles x nu, r = -dL/dq (R^T of eq. (1))
  Eigen::VectorXd muscle_force_N;
  Eigen::VectorXd excitation;       // controller output u in [0, 1] per muscle
  Eigen::VectorXd external_tau_Nm;  // controller-applied generalized forces on the mobilities
  Eigen::VectorXd tau_Nm;           // total applied generalized force
  Eigen::VectorXd qdot, udot;
  // Stick-slip friction (engine/stick_slip_friction.h): per joint 0 = stuck,
  // +1 / -1 = sliding forwards / backwards; the friction torque applied (for
  // a stuck joint the torque that holds it, |.| <= T). Scratch for the
  // holding torques.
  Eigen::VectorXi friction_mode;
  Eigen::VectorXd friction_tau_Nm;
  Eigen::VectorXd tau_free_Nm, udot_free;
  Eigen::MatrixXd stuck_response;   // d udot / d tau at the stuck joints
  S::Vector mobility_forces;        // scratch handed to Simbody
  S::Vector udot_scratch;
  S::Vector_<S::SpatialVec> body_forces, body_accelerations;  // scratch
  PinTreeData pin_tree;             // scratch of the pin-tree fast path
  Eigen::MatrixXd reduced_N;        // nu x nc, reduced_dynamics.h
  Eigen::VectorXd reduced_Ndot_cdot;  // nu
  PathScratchHandle path_scratch;   // scratch of model.path_set(), if any
};

Data make_data(const Model& model);

}  // namespace fesarm
