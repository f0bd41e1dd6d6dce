#include "engine/integrator.h"

#include <cmath>
#include <vector>

#include "engine/arkode_integrator.h"
#include "engine/sundials_integrators.h"

namespace fesarm {

int OdeProblem::residual(double t, const double* y, const double* yp, double* r) {
  const int n = size();
  std::vector<double> f(static_cast<std::size_t>(n));
  const int flag = rhs(t, y, f.data());
  if (flag != 0) return flag;
  for (int i = 0; i < n; ++i) r[i] = yp[i] - f[static_cast<std::size_t>(i)];
  return 0;
}

void validate(const IntegratorSettings& s) {
  if (s.method != "cvode" && s.method != "ida" && s.method != "erk")
    throw std::invalid_argument("integrator.method = '" + s.method +
                                "' is unknown (known: cvode, ida, erk)");
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(s.relative_tolerance) || s.relative_tolerance >= 1.0)
    throw std::invalid_argument("integrator.rtol must be in (0, 1)");
  if (!positive(s.absolute_tolerance))
    throw std::invalid_argument("integrator.atol must be positive");
  if (s.max_steps_per_output < 1) throw std::invalid_argument("integrator.max_steps must be >= 1");
  if (!(s.max_step_s >= 0.0) || !std::isfinite(s.max_step_s))
    throw std::invalid_argument("integrator.max_step_s must be >= 0");
  if (s.max_events < 0) throw std::invalid_argument("integrator max_events must be >= 0");
  if (s.max_order < 1 || s.max_order > 5)
    throw std::invalid_argument("integrator.max_order must be in [1, 5]");
  if (s.linear_solver != "bordered_lu" && s.linear_solver != "dense_lu" && s.linear_solver != "sundials_dense")
    throw std::invalid_argument("integrator linear_solver = '" + s.linear_solver +
                                "' is unknown (known: bordered_lu, dense_lu, sundials_dense)");
  if (s.jacobian != "problem" && s.jacobian != "difference_quotient")
    throw std::invalid_argument("integrator jacobian = '" + s.jacobian +
                                "' is unknown (known: problem, difference_quotient)");
  if (s.max_steps_between_jacobians < 0 || s.linear_setup_frequency < 0)
    throw std::invalid_argument("integrator Jacobian and linear-setup frequencies must be >= 0");
  if (!(s.delta_gamma_max >= 0.0) || !std::isfinite(s.delta_gamma_max))
    throw std::invalid_argument("integrator delta_gamma_max must be >= 0");
}

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings,
                                            OdeProblem& problem) {
  validate(settings);
  if (settings.method != "cvode" && problem.num_events() > 0)
    throw std::invalid_argument("integrator.method = '" + settings.method +
                                "' cannot locate events (stick-slip friction); use 'cvode'");
  if (settings.method == "erk") {
    if (problem.has_projection())
      throw std::invalid_argument("integrator.method = 'erk' cannot step a model with constraints on its "
                                  "mobilities (no projection); step its coordinates or use 'cvode'");
    return make_erk_integrator(settings, problem);
  }
  if (settings.method == "ida") {
    if (problem.has_projection())
      throw std::invalid_argument("integrator.method = 'ida' cannot step a model with constraints "
                                  "(it has no projection onto the constraint manifold); use 'cvode'");
    return make_ida_integrator(settings, problem);
  }
  return make_cvode_integrator(settings, problem);
}

}  // namespace fesarm
