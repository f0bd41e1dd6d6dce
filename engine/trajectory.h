#pragma once
// Time series of a simulation: joint angles and speeds, and per muscle
// excitation, activation, normalised fibre length and force. Written as CSV
// (header with units) and as an OpenSim .sto table.
#include <string>
#include <vector>

#include "engine/simulate.h"

namespace fesarm {

struct Trajectory {
  std::vector<std::string> columns;           // first is "time" (s)
  std::vector<std::string> units;             // one per column
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 if absent
};

class TrajectoryRecorder final : public SampleObserver {
 public:
  explicit TrajectoryRecorder(const Model& model);
  void on_sample(double t, const ArmSystem& system, const double* y) override;
  const Trajectory& trajectory() const { return traj_; }

 private:
  Trajectory traj_;
};

std::string to_csv(const Trajectory& t);
// OpenSim storage file (version 1 header, tab separated, radians).
std::string to_sto(const Trajectory& t, const std::string& name);

}  // namespace fesarm
