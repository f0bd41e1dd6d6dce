#pragma once
// One simulated movement: initial state with muscles in equilibrium, then
// integration with samples on a fixed output grid handed to an observer.
#include <functional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "engine/arm_system.h"
#include "engine/integrator.h"

namespace fesarm {

struct InitialCondition {
  // The model's coordinates and their rates (Model::coordinate_names(); the
  // mobilities, nq and nu, without a coordinate map). A constrained model's
  // mobilities are projected onto its constraints.
  Eigen::VectorXd q_rad;
  Eigen::VectorXd u_radps;   // zero if empty
  // Initial activation of every muscle. 0 = relaxed (rule: tendon exactly at
  // its slack length, zero force); > 0: fibre-tendon equilibrium at rest.
  double initial_activation = 0.0;
  // If not empty: one activation per muscle instead of initial_activation
  // (each muscle in fibre-tendon equilibrium at rest at its own activation;
  // 0 = relaxed as above).
  Eigen::VectorXd muscle_activations;
};

struct SimulationSettings {
  double duration_s = 2.0;
  double output_interval_s = 0.001;
  IntegratorSettings integrator;
  // Step the model's coordinates c, ċ (engine/coordinate_arm_system.h)
  // instead of its mobilities q, u: a constrained model then needs no
  // projection and can take any integrator (e.g. "erk"). Only for models
  // with a coordinate map (else ignored: their mobilities are the coordinates).
  bool step_coordinates = false;
  // Polled at every output sample; returning true ends the run with
  // SimulationInterrupted (a signal handler's flag, studies/stop_signal.h).
  std::function<bool()> stop_requested;
};

// Thrown by simulate() when settings.stop_requested() returned true.
class SimulationInterrupted : public std::runtime_error {
 public:
  explicit SimulationInterrupted(double t) : std::runtime_error("simulation interrupted at t = " + std::to_string(t) + " s"), time_s(t) {}
  double time_s;
};

class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  // Called at t = 0, dt, 2 dt, ..., duration with data() filled up to the
  // muscle forces and controller outputs, and y the full state vector.
  virtual void on_sample(double t, const ArmSystem& system, const double* y) = 0;
};

// Feeds every sample to two observers (the second may be null).
class ObserverPair final : public SampleObserver {
 public:
  ObserverPair(SampleObserver& first, SampleObserver* second) : first_(first), second_(second) {}
  void on_sample(double t, const ArmSystem& system, const double* y) override {
    first_.on_sample(t, system, y);
    if (second_) second_->on_sample(t, system, y);
  }

 private:
  SampleObserver& first_;
  SampleObserver* second_;
};

struct SimulationStats {
  IntegratorStats integrator;
  long samples = 0;
  double wall_time_s = 0.0;
};

// The initial state vector y0 (throws std::domain_error if a muscle has no
// equilibrium at the start posture).
std::vector<double> initial_state(const ArmSystem& system, const InitialCondition& ic,
                                  const Controller& controller);

// Samples on the output grid are bounded: every observer may keep one row
// per sample (the recorder does), so the grid bounds what a run allocates.
// 600 s at 1 kHz, the longest movement the configs allow at the default
// interval, is 600001 samples.
constexpr double kMaxOutputSamples = 1.0e6;

// Throws std::invalid_argument naming the values: duration and interval
// positive and finite, interval <= duration, at most kMaxOutputSamples + 1
// samples (duration / interval <= kMaxOutputSamples).
void validate_output_grid(double duration_s, double output_interval_s);
void validate(const SimulationSettings& settings);

// Throws IntegrationError if the integrator fails.
SimulationStats simulate(const Model& model, const Controller& controller,
                         const InitialCondition& ic, const SimulationSettings& settings,
                         SampleObserver* observer);

}  // namespace fesarm
