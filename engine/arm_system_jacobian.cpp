// ArmSystem's structured Jacobian for CVODE's Newton iterations (issue 26).
//
// y = [q | u | muscle states | controller states]. CVODE's own difference
// quotients cost one right-hand side per state (16 for the Jagodnik arm).
// But a muscle's states x_i enter the right-hand side only through its own
// derivatives xdot_i(x_i, e_i, L_i) and its force F_i(x_i, L_i), and F_i
// enters the skeleton linearly: udot = M(q)^-1 (R^T F + tau_friction +
// tau_controller - h(q, u)) (Jagodnik 2010 eq. (1)). So the column of x_ij
// is the difference quotient of muscle i alone, with
//   d udot / d x_ij = M^-1 R_i^T dF_i/dx_ij,  d qdot / d x_ij = 0,
// and only the columns of q, u and the controller's states need the whole
// right-hand side. Same increments as CVODE (the integrator passes them).
#include "engine/arm_system.h"

#include <Eigen/Cholesky>

#include "engine/added_inertia.h"

namespace fesarm {

bool ArmSystem::has_jacobian() const {
  return model_.pin_tree() != nullptr && !model_.reduced_tree() && !model_.has_constraints() &&
         !model_.has_stick_slip_friction();
}

std::vector<std::pair<int, int>> ArmSystem::jacobian_blocks() const {
  std::vector<std::pair<int, int>> blocks;
  for (int i = 0; i < model_.num_muscles(); ++i) {
    const int k = model_.muscle(i).num_states();
    if (k > 0) blocks.emplace_back(muscle_offset() + model_.muscle_state_offset(i), k);
  }
  return blocks;
}

int ArmSystem::jacobian(double t, const double* y, const double* fy, const double* increment, double* J,
                        long* rhs_calls) {
  const int n = n_;
  double* yp = jac_y_.data();
  double* fp = jac_f_.data();
  for (int i = 0; i < n; ++i) yp[i] = y[i];
  long calls = 0;
  // Column j by the whole right-hand side, as CVODE's cvLsDenseDQJac:
  // (f(y + inc e_j) - f(y)) / inc, written as N_VLinearSum(1/inc, f', -1/inc, fy) computes it.
  auto whole_column = [&](int j) {
    yp[j] = y[j] + increment[j];
    const int flag = rhs(t, yp, fp);
    ++calls;
    yp[j] = y[j];
    if (flag != 0) return flag;
    const double inc_inv = 1.0 / increment[j];
    double* col = J + static_cast<std::ptrdiff_t>(j) * n;
    for (int i = 0; i < n; ++i) col[i] = inc_inv * (fp[i] - fy[i]);
    return 0;
  };

  // The state at y: lengths, excitations, forces and M(q) of the muscle
  // columns (data_ holds them if the last right-hand side was at (t, y)).
  bool at_y = data_at_last_rhs_ && last_rhs_t_ == t;
  for (int i = 0; i < n && at_y; ++i) at_y = last_rhs_y_[static_cast<std::size_t>(i)] == y[i];
  int flag = 0;
  if (!at_y) {
    flag = rhs(t, y, fp);
    ++calls;
  }
  if (flag == 0 && has_added_inertia(data_)) {  // the controller renders inertia: no local columns
    for (int j = 0; j < n && flag == 0; ++j) flag = whole_column(j);
    *rhs_calls = calls;
    return flag;
  }
  if (flag == 0) {
    const int nu = nu_, mo = muscle_offset();
    const Eigen::LLT<PinTreeData::Mat> llt(data_.pin_tree.M);
    PinTreeData::Vec r(nu);
    for (int i = 0; i < model_.num_muscles(); ++i) {
      const MuscleModel& m = model_.muscle(i);
      const int o = mo + model_.muscle_state_offset(i), k = m.num_states();
      for (int a = 0; a < nu; ++a) r[a] = data_.moment_arm_m(i, a);
      const PinTreeData::Vec minv_r = llt.solve(r);  // M^-1 R_i^T (nu)
      const MusclePathState path{data_.muscle_length_m[i], data_.muscle_speed_mps[i]};
      const double F0 = data_.muscle_force_N[i], e = data_.excitation[i];
      double* x = yp + o;  // muscle i's states, perturbed one at a time
      double* xdot = fp + o;
      for (int s = 0; s < k; ++s) {
        const int j = o + s;
        x[s] = y[j] + increment[j];
        const double F = m.force_and_derivatives(x, e, path, xdot);
        x[s] = y[j];
        const double inc_inv = 1.0 / increment[j];
        double* col = J + static_cast<std::ptrdiff_t>(j) * n;
        for (int row = 0; row < n; ++row) col[row] = 0.0;
        for (int a = 0; a < nu; ++a) col[nq_ + a] = minv_r[a] * (inc_inv * (F - F0));
        for (int row = 0; row < k; ++row) col[o + row] = inc_inv * (xdot[row] - fy[o + row]);
      }
    }
    for (int j = 0; j < mo && flag == 0; ++j) flag = whole_column(j);
    for (int j = controller_offset(); j < n && flag == 0; ++j) flag = whole_column(j);
  }
  *rhs_calls = calls;
  return flag;
}

}  // namespace fesarm
