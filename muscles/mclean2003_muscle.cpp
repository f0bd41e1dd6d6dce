#include "muscles/mclean2003_muscle.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesarm {

MuscleTypeInfo McLean2003Muscle::type_info() {
  MuscleTypeInfo info;
  info.name = kTypeName;
  info.description =
      "Hill muscle of McLean et al. 2003 / van den Bogert (Jagodnik 2010): states a, Lce/Lceopt";
  const McLean2003Constants d;
  info.constants = {
      {"fl_width", d.fl_width, 0.1, 2.0, "-",
       "width W of the Gaussian force-length curve; 0.56 (van den Bogert's models; REFERENCE §1 range 0.56-0.63)"},
      {"tendon_strain_at_fmax", d.tendon_strain_at_fmax, 0.005, 0.2, "-",
       "SEE strain umax at Fmax; 0.04 (REFERENCE §1 range 0.033-0.05)"},
      {"activation_time_s", d.activation_time_s, 1e-4, 1.0, "s",
       "Tact; 0.05 s = McLean 2003 eq. 3 (c1 + c2 = 20 1/s)"},
      {"deactivation_time_s", d.deactivation_time_s, 1e-4, 1.0, "s",
       "Tdeact; 0.06 s = McLean 2003 eq. 3 (c2 = 16.7 1/s)"},
      {"damping", d.damping, 1e-6, 1.0, "Fmax s/Lceopt",
       "parallel CE damping; 0.001 (van den Bogert; keeps v solvable at a = 0)"},
      {"tendon_linear_stiffness_per_m", d.tendon_linear_stiffness_per_m, 0.0, 100.0, "Fmax/m",
       "small linear SEE term k1; 0.01 (van den Bogert)"},
      {"fv_A", d.fv.A, 0.05, 2.0, "-", "Hill curvature A; 0.25 (McLean 2003)"},
      {"fv_gmax", d.fv.gmax, 1.0, 3.0, "-", "eccentric plateau gmax; 1.5 (McLean 2003)"},
      {"fv_vmax", d.fv.vmax, 1.0, 30.0, "Lceopt/s", "maximum shortening velocity; 10 (McLean 2003)"},
  };
  info.make = [](const MuscleParameters& p, const NamedValues& v) {
    McLean2003Constants k;
    k.fl_width = v.at("fl_width");
    k.tendon_strain_at_fmax = v.at("tendon_strain_at_fmax");
    k.activation_time_s = v.at("activation_time_s");
    k.deactivation_time_s = v.at("deactivation_time_s");
    k.damping = v.at("damping");
    k.tendon_linear_stiffness_per_m = v.at("tendon_linear_stiffness_per_m");
    k.fv.A = v.at("fv_A");
    k.fv.gmax = v.at("fv_gmax");
    k.fv.vmax = v.at("fv_vmax");
    return std::make_unique<McLean2003Muscle>(p, k);
  };
  return info;
}

McLean2003Muscle::McLean2003Muscle(MuscleParameters params, McLean2003Constants constants)
    : params_(std::move(params)), k_(constants) {
  const double strain_length_m = k_.tendon_strain_at_fmax * params_.tendon_slack_length_m;
  tendon_.k1_per_m = k_.tendon_linear_stiffness_per_m;
  tendon_.kSEE_per_m2 = 1.0 / (strain_length_m * strain_length_m);
}

std::vector<std::string> McLean2003Muscle::state_names() const {
  return {"activation", "fiber_length"};  // OpenSim's state names
}

double McLean2003Muscle::activation_rate(double a, double u) const {
  u = std::clamp(u, 0.0, 1.0);
  // eq. (3), McLean 2003: da/dt = (u - a)(u/Tact + (1 - u)/Tdeact)
  return (u - a) * (u / k_.activation_time_s + (1.0 - u) / k_.deactivation_time_s);
}

double McLean2003Muscle::tendon_force_norm(double lce_norm, double length_m) const {
  const double x = length_m - lce_norm * params_.optimal_fibre_length_m -
                   params_.tendon_slack_length_m;
  return hill::tendon_force(x, tendon_);
}

void McLean2003Muscle::derivatives(const double* x, double excitation,
                                   const MusclePathState& path, double* xdot) const {
  force_and_derivatives(x, excitation, path, xdot);  // the same state derivatives; the force is not needed
}

void McLean2003Muscle::residual(const double* x, const double* xdot, double excitation,
                                const MusclePathState& path, double* r) const {
  const double a = x[0];
  const double lce = x[1];
  r[0] = xdot[0] - activation_rate(a, excitation);
  // Implicit Hill balance (no velocity solve): Fsee = a F1 F2(v) + b v.
  const double v = xdot[1];
  const double c = std::max(a, 0.0) * hill::force_length(lce, k_.fl_width);
  r[1] = tendon_force_norm(lce, path.length_m) -
         (c * hill::force_velocity(v, k_.fv) + k_.damping * v);
}

double McLean2003Muscle::force_and_derivatives(const double* x, double excitation, const MusclePathState& path,
                                               double* xdot) const {
  // derivatives() and force_N() with the tendon force evaluated once.
  const double a = x[0];
  const double lce = x[1];
  xdot[0] = activation_rate(a, excitation);
  const double c = std::max(a, 0.0) * hill::force_length(lce, k_.fl_width);
  const double f_see = tendon_force_norm(lce, path.length_m);
  xdot[1] = hill::solve_fibre_velocity(f_see, c, k_.damping, k_.fv);
  return params_.max_isometric_force_N * f_see;
}

double McLean2003Muscle::force_N(const double* x, const MusclePathState& path) const {
  return params_.max_isometric_force_N * tendon_force_norm(x[1], path.length_m);
}

double McLean2003Muscle::force_length_derivative_N_per_m(const double* x,
                                                         const MusclePathState& path) const {
  const double el = path.length_m - x[1] * params_.optimal_fibre_length_m -
                    params_.tendon_slack_length_m;
  return params_.max_isometric_force_N * hill::tendon_stiffness_per_m(el, tendon_);
}

void McLean2003Muscle::equilibrium_states(double activation, double length_m,
                                          double* x) const {
  if (!(activation >= 0.0 && activation <= 1.0))
    throw std::domain_error("muscle '" + params_.name + "': activation must be in [0, 1]");
  const double lopt = params_.optimal_fibre_length_m;
  const double slack_lce = (length_m - params_.tendon_slack_length_m) / lopt;
  if (!(slack_lce > 0.0)) {
    std::ostringstream msg;
    msg << "muscle '" << params_.name << "': muscle-tendon length " << length_m
        << " m is not longer than the tendon slack length "
        << params_.tendon_slack_length_m << " m; no equilibrium exists";
    throw std::domain_error(msg.str());
  }
  x[0] = activation;
  // Relaxed-muscle rule: with a = 0 any fibre length with a slack tendon is
  // an equilibrium; fesarm takes the one with the tendon exactly at its slack
  // length (zero force, fibre as long as the path allows).
  if (activation == 0.0) {
    x[1] = slack_lce;
    return;
  }
  // Active: bisection on h(Lce) = Fsee(Lce) - a F1(Lce). h(slack_lce) =
  // -a F1 < 0; at the fibre length that stretches the tendon to its strain at
  // Fmax, Fsee >= 1 >= a F1, so h >= 0 there (or Lce is clipped at 0+).
  double hi = slack_lce;
  double lo = std::max(
      (length_m - params_.tendon_slack_length_m * (1.0 + k_.tendon_strain_at_fmax)) / lopt,
      1e-6);
  auto h = [&](double lce) {
    return tendon_force_norm(lce, length_m) - activation * hill::force_length(lce, k_.fl_width);
  };
  if (h(lo) < 0.0) {
    // Even a vanishing fibre cannot stretch the tendon enough: take the
    // shortest admissible fibre (documented degenerate case).
    x[1] = lo;
    return;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) >= 0.0 ? lo : hi) = mid;
  }
  x[1] = 0.5 * (lo + hi);
}

MuscleOutputs McLean2003Muscle::outputs(const double* x, const MusclePathState& path) const {
  return {x[0], x[1], force_N(x, path)};
}

}  // namespace fesarm
