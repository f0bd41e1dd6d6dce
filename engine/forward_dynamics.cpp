#include "engine/forward_dynamics.h"

#include <cmath>
#include <stdexcept>

namespace fesarm {

Data make_data(const Model& model) {
  Data d;
  d.state = model.default_state();
  const int nq = model.nq(), nu = model.nu(), nm = model.num_muscles();
  d.q = Eigen::VectorXd::Zero(nq);
  d.u = Eigen::VectorXd::Zero(nu);
  d.muscle_length_m = Eigen::VectorXd::Zero(nm);
  d.muscle_speed_mps = Eigen::VectorXd::Zero(nm);
  d.moment_arm_m = Eigen::MatrixXd::Zero(nm, nu);
  d.muscle_force_N = Eigen::VectorXd::Zero(nm);
  d.excitation = Eigen::VectorXd::Zero(nm);
  d.external_tau_Nm = Eigen::VectorXd::Zero(nu);
  const int nc = model.num_coordinates();
  d.coordinates.c = Eigen::VectorXd::Zero(nc);
  d.coordinates.cdot = Eigen::VectorXd::Zero(nc);
  d.coordinates.J = Eigen::MatrixXd::Identity(nc, nu);
  d.coordinates.Jdot_u = Eigen::VectorXd::Zero(nc);
  d.coordinate_tau_Nm = Eigen::VectorXd::Zero(nc);
  d.added_inertia = Eigen::MatrixXd::Zero(nc, nc);
  d.reduced_N = Eigen::MatrixXd::Zero(nu, nc);
  d.reduced_Ndot_cdot = Eigen::VectorXd::Zero(nu);
  d.tau_Nm = Eigen::VectorXd::Zero(nu);
  d.qdot = Eigen::VectorXd::Zero(nq);
  d.udot = Eigen::VectorXd::Zero(nu);
  d.friction_mode = Eigen::VectorXi::Zero(nu);
  d.friction_tau_Nm = Eigen::VectorXd::Zero(nu);
  d.tau_free_Nm = Eigen::VectorXd::Zero(nu);
  d.udot_free = Eigen::VectorXd::Zero(nu);
  d.stuck_response = Eigen::MatrixXd::Zero(nu, nu);
  d.mobility_forces.resize(nu);
  d.mobility_forces = 0.0;
  d.udot_scratch.resize(nu);
  const int nb = model.matter().getNumBodies();
  d.body_forces.resize(nb);
  d.body_accelerations.resize(nb);
  if (const MusclePathSet* set = model.path_set()) d.path_scratch = PathScratchHandle(set->make_scratch());
  return d;
}

void compute_muscle_paths(const Model& model, Data& data) {
  const int nu = model.nu();
  if (const MusclePathSet* set = model.path_set()) {  // one pass for every muscle
    if (!data.path_scratch.get()) throw std::logic_error("compute_muscle_paths: Data not made for this model");
    set->compute(data.q, *data.path_scratch.get(), data.muscle_length_m, data.moment_arm_m);
    for (int i = 0; i < model.num_muscles(); ++i) {
      double speed = 0.0;
      for (int j = 0; j < nu; ++j) speed -= data.moment_arm_m(i, j) * data.u[j];  // dL/dt = -sum r_j qdot_j
      data.muscle_speed_mps[i] = speed;
    }
    return;
  }
  for (int i = 0; i < model.num_muscles(); ++i) {
    double r[64];  // moment arms of one muscle; nu <= 64 checked below
    if (nu > 64) throw std::length_error("more than 64 mobilities");
    model.path(i).compute(data.q, data.muscle_length_m[i], r);
    double speed = 0.0;
    for (int j = 0; j < nu; ++j) {
      data.moment_arm_m(i, j) = r[j];
      speed -= r[j] * data.u[j];  // dL/dt = -sum r_j qdot_j
    }
    data.muscle_speed_mps[i] = speed;
  }
}

void compute_muscle_forces(const Model& model, const double* muscle_x, Data& data) {
  for (int i = 0; i < model.num_muscles(); ++i)
    data.muscle_force_N[i] = model.muscle(i).force_N(
        muscle_x + model.muscle_state_offset(i), {data.muscle_length_m[i], data.muscle_speed_mps[i]});
}

void compute_muscle_forces_and_derivatives(const Model& model, const double* muscle_x, Data& data, double* xdot) {
  for (int i = 0; i < model.num_muscles(); ++i) {
    const int o = model.muscle_state_offset(i);
    data.muscle_force_N[i] = model.muscle(i).force_and_derivatives(
        muscle_x + o, data.excitation[i], {data.muscle_length_m[i], data.muscle_speed_mps[i]}, xdot + o);
  }
}

void compute_generalized_forces(const Model& model, Data& data) {
  // eq. (1), Jagodnik 2010: tau = R(phi) F + C_friction
  const int nm = model.num_muscles();
  for (int j = 0; j < model.nu(); ++j) {  // R^T F as a loop: Eigen's run-time-size product costs more for 6 x 2
    double tau = 0.0;
    for (int i = 0; i < nm; ++i) tau += data.moment_arm_m(i, j) * data.muscle_force_N[i];
    data.tau_Nm[j] = tau;
  }
  const auto& fr = model.friction();
  for (int j = 0; j < model.nu(); ++j) {
    const JointFriction& f = fr[static_cast<std::size_t>(j)];
    double tau_f = 0.0;
    if (f.torque_Nm > 0.0) {
      if (f.law == FrictionLaw::tanh)
        tau_f = -f.torque_Nm * std::tanh(data.u[j] / f.smoothing_speed_radps);
      else  // stick-slip: sliding joints -T sign(mode); stuck ones get their holding torque later
        tau_f = -f.torque_Nm * data.friction_mode[j];
    }
    data.friction_tau_Nm[j] = tau_f;
    if (f.torque_Nm > 0.0) data.tau_Nm[j] += tau_f;  // a + (-b) == a - b: same bits as before
    data.tau_Nm[j] += data.external_tau_Nm[j];
  }
}

void compute_accelerations(const Model& model, Data& data) {
  if (const PinTree* tree = model.pin_tree()) {
    // Pin tree without constraints (pin_tree.h): same equations, no realize().
    pin_tree_accelerations(*tree, data.pin_tree, data.q.data(), data.u.data(), data.tau_Nm.data(),
                           data.udot.data());
    data.qdot = data.u;  // pins: qdot = u
    return;
  }
  S::State& s = data.state;
  s.setTime(data.time_s);
  S::Vector& q = s.updQ();
  for (int i = 0; i < model.nq(); ++i) q[i] = data.q[i];
  S::Vector& u = s.updU();
  for (int i = 0; i < model.nu(); ++i) u[i] = data.u[i];
  if (model.matter().getNumConstraints() == 0) {
    // Tree without constraints: the O(n) articulated-body operator on the
    // applied forces (the force subsystem's, e.g. gravity, plus tau) avoids
    // the Acceleration stage and the discrete-variable invalidation.
    // tests/test_planar_arm.cpp checks it against the closed-form equations.
    model.system().realize(s, S::Stage::Dynamics);
    const S::Vector& f_sys = model.system().getMobilityForces(s, S::Stage::Dynamics);
    for (int i = 0; i < model.nu(); ++i) data.mobility_forces[i] = f_sys[i] + data.tau_Nm[i];
    data.body_forces = model.system().getRigidBodyForces(s, S::Stage::Dynamics);
    model.matter().calcAccelerationIgnoringConstraints(s, data.mobility_forces, data.body_forces,
                                                       data.udot_scratch, data.body_accelerations);
    for (int i = 0; i < model.nu(); ++i) data.udot[i] = data.udot_scratch[i];
  } else {
    for (int i = 0; i < model.nu(); ++i) data.mobility_forces[i] = data.tau_Nm[i];
    model.applied_forces().setAllMobilityForces(s, data.mobility_forces);
    model.system().realize(s, S::Stage::Acceleration);
    const S::Vector& udot = s.getUDot();
    for (int i = 0; i < model.nu(); ++i) data.udot[i] = udot[i];
  }
  const S::Vector& qdot = s.getQDot();
  for (int i = 0; i < model.nq(); ++i) data.qdot[i] = qdot[i];
}

void compute_muscle_derivatives(const Model& model, const double* x, const Data& data,
                                double* xdot) {
  for (int i = 0; i < model.num_muscles(); ++i) {
    const int o = model.muscle_state_offset(i);
    model.muscle(i).derivatives(x + o, data.excitation[i],
                                {data.muscle_length_m[i], data.muscle_speed_mps[i]}, xdot + o);
  }
}

void compute_muscle_residuals(const Model& model, const double* x, const double* xdot,
                              const Data& data, double* r) {
  for (int i = 0; i < model.num_muscles(); ++i) {
    const int o = model.muscle_state_offset(i);
    model.muscle(i).residual(x + o, xdot + o, data.excitation[i],
                             {data.muscle_length_m[i], data.muscle_speed_mps[i]}, r + o);
  }
}

double kinetic_energy_J(const Model& model, Data& data) {
  S::State& s = data.state;
  for (int i = 0; i < model.nq(); ++i) s.updQ()[i] = data.q[i];
  for (int i = 0; i < model.nu(); ++i) s.updU()[i] = data.u[i];
  model.system().realize(s, S::Stage::Velocity);
  return model.matter().calcKineticEnergy(s);
}

}  // namespace fesarm
