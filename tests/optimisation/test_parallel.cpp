#include <atomic>
#include <chrono>
#include <thread>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "optimisation/parallel.h"
#include "optimisation/random.h"

using namespace fesarm;

TEST_CASE("parallel_for calls every index exactly once", "[optimisation][parallel]") {
  for (int threads : {1, 2, 3, 8, 0}) {
    for (std::size_t count : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> calls(count);
      for (auto& c : calls) c = 0;
      parallel_for(count, threads, [&](std::size_t i) { ++calls[i]; });
      for (std::size_t i = 0; i < count; ++i) CHECK(calls[i] == 1);
    }
  }
}

TEST_CASE("parallel_for results are bit-identical for any thread count", "[optimisation][parallel]") {
  // Each index has its own generator: no shared random state.
  auto run = [](int threads) {
    std::vector<double> out(64);
    parallel_for(out.size(), threads, [&](std::size_t i) {
      Rng rng(1000 + i);
      double s = 0.0;
      for (int k = 0; k < 1000; ++k) s += standard_normal(rng) / (k + 1.0);
      out[i] = s;
    });
    return out;
  };
  const auto one = run(1);
  CHECK(run(2) == one);
  CHECK(run(5) == one);
}

TEST_CASE("parallel_for rethrows the exception of the lowest failing index", "[optimisation][parallel]") {
  for (int threads : {1, 2, 4}) {
    try {
      parallel_for(50, threads, [](std::size_t i) {
        if (i == 17 || i == 31 || i == 45) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "index 17");
    }
  }
  // The lowest index wins even when a higher one throws later.
  try {
    parallel_for(40, 2, [](std::size_t i) {
      if (i == 17) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        throw std::runtime_error("index 17");
      }
      if (i == 31) {
        std::this_thread::sleep_for(std::chrono::milliseconds(120));
        throw std::runtime_error("index 31");
      }
    });
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "index 17");
  }
}

TEST_CASE("parallel_for really runs bodies concurrently", "[optimisation][parallel]") {
  // Index 0 waits until index 1 has started: possible only on two threads.
  std::atomic<bool> second_started{false};
  parallel_for(2, 2, [&](std::size_t i) {
    if (i == 1) {
      second_started = true;
      return;
    }
    for (int k = 0; k < 2000 && !second_started; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  CHECK(second_started);
}
