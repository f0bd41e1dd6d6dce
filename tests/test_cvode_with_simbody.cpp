// Guard for the SUNDIALS/Simbody symbol clash (cmake/Dependencies.cmake):
// this binary links Simbody, whose libSimTKmath exports an old SUNDIALS with
// the same symbol names. CVODE 6 must still work and its N_V* symbols must
// resolve to the SUNDIALS 6 libraries.
#include <catch2/catch.hpp>

#include <dlfcn.h>

#include <cmath>
#include <string>

#include <Simbody.h>
#include <nvector/nvector_serial.h>

#include "engine/integrator.h"

using namespace fesarm;

namespace {
class Decay final : public OdeProblem {  // y' = -k y
 public:
  int size() const override { return 2; }
  int rhs(double, const double* y, double* ydot) override {
    ydot[0] = -3.0 * y[0];
    ydot[1] = -1000.0 * (y[1] - std::cos(y[0]));  // stiff component
    return 0;
  }
};
}  // namespace

TEST_CASE("CVODE and IDA run in a binary that also links Simbody", "[integrator][link]") {
  // Touch Simbody so that the library is really used by this binary.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  system.realizeTopology();

  Dl_info info{};
  REQUIRE(dladdr(reinterpret_cast<void*>(&N_VNew_Serial), &info) != 0);
  INFO("N_VNew_Serial resolved from " << info.dli_fname);
  CHECK(std::string(info.dli_fname).find("sundials") != std::string::npos);
  CHECK(std::string(info.dli_fname).find("SimTK") == std::string::npos);

  for (const char* method : {"cvode", "ida"}) {
    Decay p;
    IntegratorSettings s;
    s.method = method;
    s.relative_tolerance = 1e-10;
    s.absolute_tolerance = 1e-12;
    auto integ = make_integrator(s, p);
    const double y0[2] = {1.0, 1.0};
    integ->initialize(0.0, y0);
    double y[2];
    integ->advance(1.0, y);
    INFO(method);
    CHECK(y[0] == Approx(std::exp(-3.0)).epsilon(1e-8));
    CHECK(integ->stats().steps > 10);
  }
}

TEST_CASE("integrator failures are reported with the solver's reason", "[integrator]") {
  class Blowup final : public OdeProblem {
   public:
    int size() const override { return 1; }
    int rhs(double t, const double*, double* ydot) override {
      ydot[0] = t > 0.5 ? std::nan("") : 1.0;  // NaN after t = 0.5
      return 0;
    }
  } p;
  IntegratorSettings s;
  auto integ = make_integrator(s, p);
  const double y0[1] = {0.0};
  integ->initialize(0.0, y0);
  double y[1];
  CHECK_THROWS_AS(integ->advance(1.0, y), IntegrationError);
  try {
    integ->initialize(0.0, y0);
    integ->advance(1.0, y);
  } catch (const IntegrationError& e) {
    CHECK_THAT(e.what(), Catch::Contains("CVODE") && Catch::Contains("t = 0.5"));
    CHECK(e.time_s == Approx(0.5).margin(1e-3));
  }
  s.method = "rk4";
  CHECK_THROWS_WITH(make_integrator(s, p), Catch::Contains("'rk4'") && Catch::Contains("cvode"));
}
