#include "studies/jagodnik2010/reaching_tasks.h"

#include "optimisation/random.h"

namespace fesarm {

std::vector<ReachingTask> training_tasks() {
  std::vector<ReachingTask> tasks;
  const double v[2] = {20.0, 80.0};
  for (int s = 0; s < 4; ++s)
    for (int e = 0; e < 4; ++e)
      if (s != e) tasks.push_back({{v[s >> 1], v[s & 1]}, {v[e >> 1], v[e & 1]}});
  return tasks;
}

std::vector<ReachingTask> random_tasks(int n, std::uint64_t seed, double lo, double hi) {
  Rng rng(seed);
  std::vector<ReachingTask> tasks;
  for (int i = 0; i < n; ++i) {
    ReachingTask t;
    for (int j = 0; j < 2; ++j) t.start_deg[j] = lo + (hi - lo) * uniform01(rng);
    for (int j = 0; j < 2; ++j) t.target_deg[j] = lo + (hi - lo) * uniform01(rng);
    tasks.push_back(t);
  }
  return tasks;
}

}  // namespace fesarm
