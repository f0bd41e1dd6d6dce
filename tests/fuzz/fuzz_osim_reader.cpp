// libFuzzer target for the .osim reader (issue 7).
//
// Contract under test: any byte string either parses into an OsimModel whose
// every index and number is usable downstream, or throws OsimError (naming
// the element). A crash, a sanitizer report, any other exception, or a parsed
// model with an out-of-range index or a non-finite number is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "arm_models/holzbaur2005/osim_model.h"

namespace {

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_osim_reader: parsed model violates: %s\n", what);
  std::abort();
}

bool finite(const fesarm::holz::V3<double>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool finite(const fesarm::holz::Xform<double>& X) {
  for (double r : X.R.m) if (!std::isfinite(r)) return false;
  return finite(X.p);
}
bool in_range(int i, std::size_t n) { return i >= 0 && static_cast<std::size_t>(i) < n; }
bool optional_in_range(int i, std::size_t n) { return i == -1 || in_range(i, n); }

void check_invariants(const fesarm::OsimModel& m) {
  const std::size_t nb = m.bodies.size(), nc = m.coordinates.size(), nf = m.functions.size(),
                    nw = m.wrap_objects.size();
  require(finite(m.gravity_mps2), "gravity finite");
  for (std::size_t b = 0; b < nb; ++b) {
    const fesarm::OsimJoint& j = m.bodies[b].joint;
    // bodies[0] = ground; every other body's parent precedes it.
    require(b == 0 ? j.parent == -1 : (j.parent >= 0 && static_cast<std::size_t>(j.parent) < b),
            "parents precede children");
    require(finite(j.X_PF) && finite(j.X_BM), "joint frames finite");
    for (const auto& ax : j.axes) {
      require(optional_in_range(ax.coordinate, nc), "axis coordinate index");
      require(optional_in_range(ax.function, nf), "axis function index");
      require(finite(ax.axis), "axis finite");
    }
  }
  for (const auto& c : m.coordinates) {
    require(std::isfinite(c.default_value) && std::isfinite(c.range_min) && std::isfinite(c.range_max),
            "coordinate numbers finite");
    require(optional_in_range(c.coupler_function, nf), "coupler function index");
    require(optional_in_range(c.coupler_independent, nc), "coupler independent index");
  }
  for (const auto& w : m.wrap_objects) {
    require(in_range(w.body, nb), "wrap body index");
    require(finite(w.X_BW) && finite(w.dimensions_m), "wrap frame finite");
    require(std::isfinite(w.radius_m) && std::isfinite(w.length_m) && std::isfinite(w.inner_radius_m) &&
                std::isfinite(w.outer_radius_m),
            "wrap sizes finite");
  }
  for (const auto& mu : m.muscles) {
    require(std::isfinite(mu.max_isometric_force_N) && std::isfinite(mu.optimal_fibre_length_m) &&
                std::isfinite(mu.tendon_slack_length_m) && std::isfinite(mu.pennation_angle_rad),
            "muscle parameters finite");
    for (const auto& p : mu.points) {
      require(in_range(p.body, nb), "path point body index");
      require(optional_in_range(p.condition_coordinate, nc), "conditional point coordinate index");
      require(finite(p.location_m), "path point finite");
    }
    for (const auto& w : mu.wraps) require(in_range(w.wrap_object, nw), "path wrap object index");
  }
  // Every function evaluates to a finite value inside and outside its knots.
  for (const auto& f : m.functions)
    for (double x : {-10.0, -1.0, 0.0, 0.5, 1.0, 10.0}) require(std::isfinite(f(x)), "function finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_invariants(fesarm::read_osim_model_from_string(text, "fuzz.osim"));
  } catch (const fesarm::OsimError&) {
    // the documented failure: a message naming the element
  }
  return 0;
}
