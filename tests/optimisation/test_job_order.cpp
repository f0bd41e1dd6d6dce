// Longest-first scheduling of a batch (optimisation/job_order.h): the
// order, and that a thread evaluator with a key gives the bits of index
// order while starting the jobs the last batch found longest first.
#include <mutex>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "optimisation/batch_evaluator.h"
#include "optimisation/job_order.h"

using namespace fesarm;

TEST_CASE("LongestFirst: index order until timed, then by decreasing last time, untimed kinds first",
          "[optimisation][parallel]") {
  LongestFirst s;
  const std::vector<std::size_t> keys{7, 3, 9, 3};
  CHECK(s.order(keys) == std::vector<std::size_t>{0, 1, 2, 3});
  s.record({7, 3, 9}, {0.5, 2.0, 1.0});
  CHECK(s.order(keys) == std::vector<std::size_t>{1, 3, 2, 0});  // 3 (2.0) twice, in index order; 9; 7
  CHECK(s.order({7, 42, 9, 5}) == std::vector<std::size_t>{1, 3, 2, 0});  // 42 and 5 never timed: first
  s.record({9, 9}, {0.1, 3.0});  // a kind twice in one batch: the last time is kept
  CHECK(s.order({7, 9, 3}) == std::vector<std::size_t>{1, 2, 0});
}

namespace {
// A job whose CPU time grows with its input: n iterations of a recurrence.
double spin(double n) {
  double x = 0.5;
  for (long k = 0; k < static_cast<long>(n); ++k) x = 3.9 * x * (1.0 - x);
  return x;
}
}  // namespace

TEST_CASE("thread evaluator with a key: same outputs as index order, jobs started longest first",
          "[optimisation][parallel]") {
  const std::vector<JobInput> inputs{{2e5}, {1e3}, {4e6}, {3e4}, {1e6}};
  std::mutex m;
  std::vector<std::size_t> started;
  const Job job = [&](const JobInput& in) {
    {
      std::lock_guard<std::mutex> lock(m);
      started.push_back(static_cast<std::size_t>(in[0]));
    }
    return JobOutput{spin(in[0]), in[0]};
  };
  const JobKey key = [](const JobInput& in) { return static_cast<std::size_t>(in[0]); };
  const auto plain = make_thread_evaluator(job, 1);
  const auto reference = plain->map(inputs);
  started.clear();
  const auto lpt = make_thread_evaluator(job, 1, key);
  CHECK(lpt->map(inputs) == reference);  // first batch: nothing timed yet, index order
  CHECK(started == std::vector<std::size_t>{200000, 1000, 4000000, 30000, 1000000});
  started.clear();
  CHECK(lpt->map(inputs) == reference);
  CHECK(started == std::vector<std::size_t>{4000000, 1000000, 200000, 30000, 1000});
  for (int threads : {2, 3}) {
    const auto two = make_thread_evaluator(job, threads, key);
    for (int k = 0; k < 3; ++k) CHECK(two->map(inputs) == reference);
  }
}

TEST_CASE("thread evaluator with a key: the lowest failing index is rethrown whatever the order",
          "[optimisation][parallel]") {
  const Job job = [](const JobInput& in) {
    if (in[0] < 0) throw std::runtime_error("job " + std::to_string(static_cast<int>(-in[0])));
    return JobOutput{spin(in[0])};
  };
  const auto ev = make_thread_evaluator(job, 2, [](const JobInput& in) { return static_cast<std::size_t>(in[1]); });
  ev->map({{1e6, 0}, {1e3, 1}, {1e5, 2}, {1e4, 3}});  // times the kinds: started 0, 2, 3, 1 next
  try {
    ev->map({{1e6, 0}, {-1, 1}, {1e5, 2}, {-3, 3}});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "job 1");
  }
}
