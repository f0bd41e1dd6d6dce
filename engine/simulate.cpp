#include "engine/simulate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "engine/constraint_projection.h"
#include "engine/coordinate_arm_system.h"
#include "engine/forward_dynamics.h"

namespace fesarm {

std::vector<double> initial_state(const ArmSystem& system, const InitialCondition& ic,
                                  const Controller& controller) {
  const Model& model = system.model();
  const CoordinateMap* map = model.coordinate_map();
  const int n_pos = map ? model.num_coordinates() : model.nq();
  const int n_vel = map ? model.num_coordinates() : model.nu();
  if (ic.q_rad.size() != n_pos)
    throw std::invalid_argument("initial posture needs " + std::to_string(n_pos) + " angles");
  if (ic.u_radps.size() != 0 && ic.u_radps.size() != n_vel)
    throw std::invalid_argument("initial speeds need " + std::to_string(n_vel) + " values");
  if (!ic.q_rad.allFinite() || (ic.u_radps.size() && !ic.u_radps.allFinite()))
    throw std::invalid_argument("initial state must be finite");
  Data d = make_data(model);
  if (map) {  // coordinates -> mobilities on the constraint manifold
    const Eigen::VectorXd cdot = ic.u_radps.size() ? ic.u_radps : Eigen::VectorXd::Zero(n_vel);
    map->mobilities(ic.q_rad, cdot, d.q, d.u);
  } else {
    d.q = ic.q_rad;
    if (ic.u_radps.size()) d.u = ic.u_radps;
  }
  if (model.has_constraints()) project_mobilities(model, d.state, d.q.data(), d.u.data());
  std::vector<double> y(static_cast<std::size_t>(system.size()), 0.0);
  for (int i = 0; i < model.nq(); ++i) y[static_cast<std::size_t>(i)] = d.q[i];
  for (int i = 0; i < model.nu(); ++i) y[static_cast<std::size_t>(model.nq() + i)] = d.u[i];
  compute_muscle_paths(model, d);
  if (ic.muscle_activations.size() != 0 && ic.muscle_activations.size() != model.num_muscles())
    throw std::invalid_argument("initial activations need " + std::to_string(model.num_muscles()) + " values");
  for (int i = 0; i < model.num_muscles(); ++i)
    model.muscle(i).equilibrium_states(
        ic.muscle_activations.size() ? ic.muscle_activations[i] : ic.initial_activation, d.muscle_length_m[i],
        y.data() + system.muscle_offset() + model.muscle_state_offset(i));
  const std::vector<double> xc = controller.initial_states();
  for (std::size_t i = 0; i < xc.size(); ++i)
    y[static_cast<std::size_t>(system.controller_offset()) + i] = xc[i];
  return y;
}

void validate_output_grid(double duration_s, double output_interval_s) {
  auto text = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument("duration " + text(duration_s) + " s: must be positive and finite");
  if (!(output_interval_s > 0.0) || !(output_interval_s <= duration_s))
    throw std::invalid_argument("output interval " + text(output_interval_s) + " s: must be in (0, duration = " +
                                text(duration_s) + " s]");
  const double samples = duration_s / output_interval_s;
  if (!(samples <= kMaxOutputSamples))
    throw std::invalid_argument("output interval " + text(output_interval_s) + " s over a duration of " +
                                text(duration_s) + " s gives " + text(samples) + " output samples; at most " +
                                text(kMaxOutputSamples) + " are allowed (one row of the time series each), so " +
                                "the interval must be >= " + text(duration_s / kMaxOutputSamples) + " s");
}

void validate(const SimulationSettings& s) {
  validate_output_grid(s.duration_s, s.output_interval_s);
  validate(s.integrator);
}

SimulationStats simulate(const Model& model, const Controller& controller,
                         const InitialCondition& ic, const SimulationSettings& settings,
                         SampleObserver* observer) {
  validate(settings);
  const auto wall0 = std::chrono::steady_clock::now();
  ArmSystem system(model, controller);
  std::vector<double> y = initial_state(system, ic, controller);
  // In coordinates: the integrator steps yc, y is its image on the manifold.
  std::unique_ptr<CoordinateArmSystem> coordinates;
  std::vector<double> yc;
  if (settings.step_coordinates && model.coordinate_map()) {
    coordinates = std::make_unique<CoordinateArmSystem>(system);
    yc.resize(static_cast<std::size_t>(coordinates->size()));
    coordinates->from_mobilities(0.0, y.data(), yc.data());
  }
  auto integrator = coordinates ? make_integrator(settings.integrator, *coordinates)
                                : make_integrator(settings.integrator, system);
  integrator->initialize(0.0, coordinates ? yc.data() : y.data());
  const long n_out = std::lround(settings.duration_s / settings.output_interval_s);
  std::vector<double> correction(y.size(), 0.0);
  SimulationStats stats;
  for (long k = 0; k <= n_out; ++k) {
    const double t = (k == n_out) ? settings.duration_s
                                  : static_cast<double>(k) * settings.output_interval_s;
    if (settings.stop_requested && settings.stop_requested()) throw SimulationInterrupted(t);
    // The controller's output interval (ControllerInput::output_interval):
    // while integrating [t_k-1, t_k] k - 1 if the steps end at the outputs,
    // else unknown (steps cross them); at the sample t_k the interval it opens.
    system.set_output_interval(settings.integrator.stop_at_outputs && k > 0 ? k - 1 : -1);
    if (coordinates) {
      integrator->advance(t, yc.data());
      coordinates->to_mobilities(yc.data(), y.data());
    } else {
      integrator->advance(t, y.data());
    }
    system.set_output_interval(k);
    if (observer && coordinates) {
      system.evaluate_outputs(t, y.data());
      observer->on_sample(t, system, y.data());
    } else if (observer) {
      // The integrator projects its steps; its interpolated output between
      // steps is projected here (for the observer only).
      if (system.has_projection() && system.project(t, y.data(), correction.data(), nullptr) == 0)
        for (std::size_t i = 0; i < y.size(); ++i) y[i] += correction[i];
      system.evaluate_outputs(t, y.data());
      observer->on_sample(t, system, y.data());
    }
    ++stats.samples;
  }
  stats.integrator = integrator->stats();
  stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return stats;
}

}  // namespace fesarm
