#pragma once
// SUNDIALS back ends (CVODE BDF and IDA). Private to the engine; use
// make_integrator() from integrator.h.
#include <memory>

#include "engine/integrator.h"

namespace fesarm {
std::unique_ptr<Integrator> make_cvode_integrator(const IntegratorSettings&, OdeProblem&);
std::unique_ptr<Integrator> make_ida_integrator(const IntegratorSettings&, OdeProblem&);
}  // namespace fesarm
