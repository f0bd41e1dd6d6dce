#pragma once
// Reaching tasks of Jagodnik 2010 §2.2-2.3.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fesarm {

struct ReachingTask {
  Eigen::Vector2d start_deg;
  Eigen::Vector2d target_deg;
};

// The N_m = 12 training tasks: every start/end combination with each joint
// at 20 or 80 deg, start != end.
std::vector<ReachingTask> training_tasks();

// n random tasks, start and target uniform in [lo, hi] deg for both joints,
// from a portable generator (same tasks on every machine for a seed).
std::vector<ReachingTask> random_tasks(int n, std::uint64_t seed, double lo_deg = 20.0,
                                       double hi_deg = 80.0);

}  // namespace fesarm
