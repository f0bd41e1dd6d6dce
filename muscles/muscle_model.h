#pragma once
// The muscle-model interface. A muscle model is immutable once constructed;
// its states live in the caller's state vector (MuJoCo style: model apart
// from data). Adding a model = one class behind this interface plus one
// registration line in builtin_muscles.cpp (see muscle_registry.h).
#include <string>
#include <string_view>
#include <vector>

namespace fesarm {

// Per-muscle anatomical parameters (Jagodnik 2010 Table 2 style).
struct MuscleParameters {
  std::string name;
  double max_isometric_force_N = 0.0;   // Fmax
  double optimal_fibre_length_m = 0.0;  // Lceopt
  double tendon_slack_length_m = 0.0;   // Lslack
};

// What the skeleton tells a muscle at one instant.
struct MusclePathState {
  double length_m = 0.0;                 // muscle-tendon length Lm
  double lengthening_speed_mps = 0.0;    // dLm/dt
};

// Quantities reported per muscle (for the recorder and the studies).
struct MuscleOutputs {
  double activation = 0.0;               // a, 0..1
  double normalised_fibre_length = 0.0;  // Lce / Lceopt
  double force_N = 0.0;                  // tendon force
};

class MuscleModel {
 public:
  virtual ~MuscleModel() = default;

  virtual std::string_view type_name() const = 0;
  virtual const MuscleParameters& parameters() const = 0;

  virtual int num_states() const = 0;
  virtual std::vector<std::string> state_names() const = 0;

  // Explicit form: xdot = f(x, excitation, path).
  virtual void derivatives(const double* x, double excitation,
                           const MusclePathState& path, double* xdot) const = 0;

  // Implicit form r(x, xdot, excitation, path) = 0 (num_states residuals).
  // The default is r = xdot - f(x); models with a genuinely implicit
  // formulation (e.g. the Hill balance without solving for the fibre
  // velocity) override it, which gives the IDA integrator an independent
  // cross-check of the explicit velocity solve.
  virtual void residual(const double* x, const double* xdot, double excitation,
                        const MusclePathState& path, double* r) const;

  // Force (N) transmitted to the skeleton (tendon force), given the states
  // and the path's length and lengthening speed.
  virtual double force_N(const double* x, const MusclePathState& path) const = 0;

  // Both in one call (the engine's right-hand side and its Jacobian need
  // both at the same x): writes derivatives() into xdot and returns
  // force_N(), bit for bit; models whose two share work (the tendon force of
  // a Hill model) override it.
  virtual double force_and_derivatives(const double* x, double excitation, const MusclePathState& path,
                                       double* xdot) const {
    derivatives(x, excitation, path, xdot);
    return force_N(x, path);
  }

  // dF/dLm (N/m) at fixed muscle states: the instantaneous series stiffness
  // seen by the skeleton (needed by stiffness analyses).
  virtual double force_length_derivative_N_per_m(const double* x,
                                                 const MusclePathState& path) const = 0;

  // Muscle states in equilibrium (tendon force = fibre force, fibre at rest)
  // for a given activation at muscle-tendon length length_m. Throws
  // std::domain_error if no equilibrium exists (e.g. Lm < tendon slack).
  virtual void equilibrium_states(double activation, double length_m,
                                  double* x) const = 0;

  virtual MuscleOutputs outputs(const double* x, const MusclePathState& path) const = 0;
  // outputs(x, path).activation alone, bit for bit; models whose activation
  // is a state override it (no force evaluation: observers that need only
  // the activation call it at every output sample).
  virtual double activation_output(const double* x, const MusclePathState& path) const {
    return outputs(x, path).activation;
  }
};

}  // namespace fesarm
