#pragma once
// Shared by the SA speculation tests: a box, a short schedule and the
// bit-for-bit comparison of two runs.
#include <cstring>

#include <catch2/catch.hpp>

#include "optimisation/simulated_annealing.h"

namespace fesarm::test {

inline Bounds box(int n, double lo, double hi) {
  return {Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi)};
}

// A fast schedule: NS 4, NT 3, RT 0.7, T 10 -> 1e-4 (33 temperatures).
inline SimulatedAnnealingSettings speculation_schedule() {
  SimulatedAnnealingSettings s;
  s.ns = 4;
  s.nt = 3;
  s.rt = 0.7;
  s.initial_temperature = 10.0;
  s.min_temperature = 1e-4;
  s.seed = 17;
  return s;
}

inline bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The two runs ended in the same state: point, f, counters, VM, T, stop reason.
inline void require_same(const SimulatedAnnealingResult& a, const SimulatedAnnealingResult& b) {
  REQUIRE(same_bits(a.x, b.x));
  REQUIRE(std::memcmp(&a.f, &b.f, sizeof a.f) == 0);
  REQUIRE(a.evaluations == b.evaluations);
  REQUIRE(a.nonfinite_evaluations == b.nonfinite_evaluations);
  REQUIRE(a.accepted == b.accepted);
  REQUIRE(a.out_of_bounds == b.out_of_bounds);
  REQUIRE(a.steps == b.steps);
  REQUIRE(a.stop_reason == b.stop_reason);
  REQUIRE(same_bits(a.step_lengths, b.step_lengths));
  REQUIRE(a.temperature == b.temperature);
}

}  // namespace fesarm::test
