#pragma once
// ARKODE's explicit Runge-Kutta stepper (ERKStep) as an Integrator, for
// non-stiff problems without projection or events. Private to the engine;
// use make_integrator() with IntegratorSettings::method = "erk".
#include <memory>

#include "engine/integrator.h"

namespace fesarm {
std::unique_ptr<Integrator> make_erk_integrator(const IntegratorSettings&, OdeProblem&);
}  // namespace fesarm
