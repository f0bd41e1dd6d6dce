#pragma once
// Integrators over a generic ODE/DAE problem. The integrator knows nothing
// of arms or muscles: it sees a state vector y and a right-hand side (or an
// implicit residual).
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fesarm {

class OdeProblem {
 public:
  virtual ~OdeProblem() = default;
  virtual int size() const = 0;
  // Explicit form ydot = f(t, y). Return 0 on success, > 0 for a recoverable
  // failure (the integrator retries with a smaller step), < 0 to abort.
  virtual int rhs(double t, const double* y, double* ydot) = 0;
  // Implicit form r(t, y, yp) = 0. Default: r = yp - f(t, y).
  virtual int residual(double t, const double* y, const double* yp, double* r);
  // Problems whose solutions lie on a manifold (e.g. an arm with holonomic
  // constraints) project each accepted step back onto it: write the
  // correction (y + correction is on the manifold) and, if error_estimate is
  // not null, remove its component normal to the manifold. Return codes as
  // for rhs(). Only CVODE supports it (make_integrator() refuses IDA).
  virtual bool has_projection() const { return false; }
  virtual int project(double t, const double* y, double* correction, double* error_estimate) { return -1; }

  // Events (a hybrid system, e.g. stick-slip friction): num_events() switching
  // functions g(t, y) whose zeros the integrator locates (CVODE root finding),
  // only where g decreases through zero (g >= 0 in the current mode).
  // The right-hand side must be smooth between events: its discrete modes
  // change only in begin_events() and on_events().
  virtual int num_events() const { return 0; }
  virtual void event_functions(double t, const double* y, double* g) { (void)t; (void)y; (void)g; }
  // Called once at t0 to set the modes from the initial state.
  virtual void begin_events(double t0, const double* y0) { (void)t0; (void)y0; }
  // Called at an event time with which[i] != 0 for the zeros found; may
  // change the modes and y (the integrator restarts from y at t).
  virtual void on_events(double t, double* y, const int* which) { (void)t; (void)y; (void)which; }

  // The Jacobian df/dy of the explicit form for the Newton iterations, for
  // problems that know its structure (engine/arm_system.h): at (t, y), with
  // fy = f(t, y), write J (n x n, column-major, J[j*n + i] = df_i/dy_j).
  // increment[j] is the integrator's difference-quotient increment of y_j
  // (CVODE's rule); a problem may difference some columns with it and
  // compute others analytically. *rhs_calls = the right-hand sides it
  // evaluated (for the statistics). Return codes as for rhs(). Used only if
  // has_jacobian() and IntegratorSettings::jacobian is "problem".
  virtual bool has_jacobian() const { return false; }
  virtual int jacobian(double t, const double* y, const double* fy, const double* increment, double* J,
                       long* rhs_calls) {
    (void)t; (void)y; (void)fy; (void)increment; (void)J; (void)rhs_calls;
    return -1;
  }
  // With has_jacobian(): diagonal blocks (first index, size <= 4) of states
  // that couple to each other only through the remaining ("border") states,
  // i.e. df_r/dy_j = 0 for r and j in different blocks (the arm: one block
  // per muscle). The Newton systems are then solved by block elimination
  // (engine/bordered_lu_solver.h), which checks the promise at every setup.
  // Empty: no such structure.
  virtual std::vector<std::pair<int, int>> jacobian_blocks() const { return {}; }
};

struct IntegratorSettings {
  // "cvode" (BDF, default), "ida" (implicit DAE form) or "erk" (ARKODE's
  // explicit Dormand-Prince 5(4), engine/arkode_integrator.h: for non-stiff
  // problems without projection or events).
  std::string method = "cvode";
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  long max_steps_per_output = 20000;
  double max_step_s = 0.0;        // 0 = no limit
  long max_events = 100000;       // per simulation; more is taken as chattering (IntegrationError)
  int max_order = 5;
  // Linear solver of the Newton iterations: "bordered_lu" (default) = block
  // elimination where the problem's own Jacobian is used and the problem
  // declares its block structure (OdeProblem::jacobian_blocks,
  // engine/bordered_lu_solver.h; the Jagodnik arm: ~1/4 of the dense LU's
  // operations per solve), else fesarm's dense LU; "dense_lu" = always
  // fesarm's dense LU (engine/dense_lu_solver.h); "sundials_dense" =
  // SUNDIALS' SUNLinSol_Dense. The two dense ones have the same arithmetic
  // and identical results; block elimination rounds differently.
  std::string linear_solver = "bordered_lu";
  // Vector kernels: true = compile-time-size loops for the sizes
  // engine/fixed_size_vector_ops.h has (16 states), false = SUNDIALS' serial
  // ones. Identical results; the first is faster.
  bool fixed_size_vectors = true;
  // Jacobian of the Newton iterations (CVODE only): "problem" = the
  // problem's own (OdeProblem::jacobian, e.g. the arm's structured one:
  // 4 + controller-state right-hand sides instead of one per state) where it
  // has one, else CVODE's difference quotients; "difference_quotient" =
  // always CVODE's (one right-hand side per state).
  std::string jacobian = "problem";
  // CVODE's reuse policy of the Jacobian and of the Newton matrix; 0 = the
  // defaults: CVODE's (51 steps between Jacobians, a new I - gamma J at least
  // every 20 steps or when gamma changed by more than 30 %), except 8 and 10
  // steps with the problem's own Jacobian (cheap enough that fresher
  // matrices pay: fewer Newton iterations and steps, bench/RESULTS.md).
  long max_steps_between_jacobians = 0;   // CVodeSetJacEvalFrequency (msbj)
  long linear_setup_frequency = 0;        // CVodeSetLSetupFrequency (msbp)
  double delta_gamma_max = 0.0;           // CVodeSetDeltaGammaMaxLSetup (dgmax)
  // End a step exactly at every output time (CVodeSetStopTime,
  // ERKStepSetStopTime) instead of stepping past it and interpolating;
  // simulate() then tells the controller which output interval is being
  // integrated (ControllerInput::output_interval). Pays with "erk" where the
  // right-hand side has kinks at the output times (a controller input
  // interpolated linearly between samples on the output grid): no step
  // contains one.
  bool stop_at_outputs = false;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;        // including those for finite-difference Jacobians
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_convergence_failures = 0;
  long events = 0;                 // zeros of the problem's event functions handled
  long newton_iterations = 0;
  long linear_setups = 0;          // factorisations of the Newton matrix
};

// Thrown when the integrator cannot continue; the message names the
// method, the time reached and the solver's own reason.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(const std::string& what, double t) : std::runtime_error(what), time_s(t) {}
  double time_s;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual void initialize(double t0, const double* y0) = 0;
  // Advance to t_out and write y(t_out) (interpolated) into y_out.
  virtual void advance(double t_out, double* y_out) = 0;
  virtual IntegratorStats stats() const = 0;
};

// Throws std::invalid_argument for an unknown method or bad tolerances.
std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings,
                                            OdeProblem& problem);
void validate(const IntegratorSettings& settings);

}  // namespace fesarm
