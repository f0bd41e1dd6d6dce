#include "optimisation/job_order.h"

#include <algorithm>
#include <ctime>
#include <numeric>

namespace fesarm {

std::vector<std::size_t> LongestFirst::order(const std::vector<std::size_t>& keys) const {
  const std::size_t n = keys.size();
  std::vector<double> estimate(n);
  std::vector<char> known(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = seconds_.find(keys[i]);
    if (it != seconds_.end()) {
      known[i] = 1;
      estimate[i] = it->second;
    }
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (known[a] != known[b]) return known[a] < known[b];  // untimed first
    return known[a] && estimate[a] > estimate[b];
  });
  return order;
}

void LongestFirst::record(const std::vector<std::size_t>& keys, const std::vector<double>& seconds) {
  for (std::size_t i = 0; i < keys.size() && i < seconds.size(); ++i) seconds_[keys[i]] = seconds[i];
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace fesarm
