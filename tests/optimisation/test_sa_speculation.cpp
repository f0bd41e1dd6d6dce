// Simulated annealing by speculation (issue 27): k trial points evaluated at
// once, taken in order, discarded after the first acceptance; the same
// trajectory, result and checkpoints for every k with the counter stream.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/atomic_file.h"
#include "optimisation/batch_evaluator.h"
#include "optimisation/cmaes.h"
#include "optimisation/simulated_annealing.h"
#include "optimisation/test_functions.h"
#include "sa_speculation_support.h"
#include "temp_path.h"

using namespace fesarm;
using Catch::Matchers::Contains;
using fesarm::test::box;
using fesarm::test::require_same;
using fesarm::test::same_bits;

namespace {

// A batch objective that records every point it was asked for.
BatchObjective recording(Objective f, std::vector<Eigen::VectorXd>& asked, std::vector<std::size_t>& batch_sizes) {
  return [f, &asked, &batch_sizes](const std::vector<Eigen::VectorXd>& xs) {
    batch_sizes.push_back(xs.size());
    std::vector<double> v;
    for (const auto& x : xs) {
      asked.push_back(x);
      v.push_back(f(x));
    }
    return v;
  };
}

}  // namespace

TEST_CASE("SA speculation: every k gives the trajectory of k = 1, bit for bit", "[optimisation][sa][speculation]") {
  const Bounds b = box(3, -5.12, 5.12);
  const Eigen::Vector3d x0(4.0, -3.5, 2.0);
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  std::vector<Eigen::VectorXd> seq_points;
  std::vector<std::size_t> seq_batches;
  const auto sequential = simulated_annealing_batch(recording(rastrigin, seq_points, seq_batches), b, x0, s);
  REQUIRE(sequential.stop_reason == StopReason::min_temperature);
  REQUIRE(sequential.session_objective_calls == sequential.evaluations);
  for (int k : {2, 3, 7, 64}) {
    INFO("k = " << k);
    s.speculation = k;
    std::vector<Eigen::VectorXd> points;
    std::vector<std::size_t> batches;
    const auto r = simulated_annealing_batch(recording(rastrigin, points, batches), b, x0, s);
    require_same(sequential, r);
    CHECK(r.session_objective_calls == static_cast<long>(points.size()));
    CHECK(r.session_objective_calls >= r.evaluations);
    // Fewer rounds than evaluations: the point of speculating.
    CHECK(static_cast<long>(batches.size()) < r.evaluations);
    // The used evaluations are the sequential ones, in order: every
    // sequential point was asked for in this run too.
    std::size_t j = 0;
    for (const auto& p : points)
      if (j < seq_points.size() && same_bits(p, seq_points[j])) ++j;
    CHECK(j == seq_points.size());
  }
  // The Objective overload (one point at a time) is the same algorithm.
  s.speculation = 5;
  require_same(sequential, simulated_annealing(rastrigin, b, x0, s));
}

TEST_CASE("SA linear speculation: useful trials per round follow the acceptance ratio", "[optimisation][sa][speculation]") {
  // With acceptance ratio p, a round of k trials yields (1 - (1-p)^k)/p used
  // evaluations on average (geometric until the first acceptance). Corana's
  // step control keeps p near 0.4-0.6, so speculation gives about 2x.
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  s.speculation = 16;
  s.speculation_mode = SaSpeculationMode::linear;
  std::vector<Eigen::VectorXd> points;
  std::vector<std::size_t> batches;
  const auto r = simulated_annealing_batch(recording(rastrigin, points, batches), box(3, -5.12, 5.12),
                                           Eigen::Vector3d(4.0, -3.5, 2.0), s);
  const double p = static_cast<double>(r.accepted) / r.evaluations;
  const double per_round = static_cast<double>(r.evaluations) / batches.size();
  INFO("acceptance " << p << ", used evaluations per round " << per_round);
  CHECK(p > 0.2);
  CHECK(p < 0.8);
  CHECK(per_round == Approx((1.0 - std::pow(1.0 - p, 16)) / p).epsilon(0.25));
}

TEST_CASE("SA speculation: a checkpoint written with one k resumes with another, bit-identical",
          "[optimisation][sa][speculation]") {
  const Bounds b = box(2, -10, 10);
  const Eigen::Vector2d x0(2.354471, -0.319186);
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  const auto straight = simulated_annealing(judge, b, x0, s);
  const std::string path = fesarm::test::temp_path("speculation.ckpt");
  s.checkpoint.path = path;
  s.speculation = 3;
  s.max_evaluations = straight.evaluations / 3;
  const auto first = simulated_annealing(judge, b, x0, s);
  REQUIRE(first.stop_reason == StopReason::max_evaluations);
  REQUIRE(first.evaluations == s.max_evaluations);  // speculation never runs past the limit
  CHECK_THAT(read_file(path), Contains("fingerprint.random_stream counter"));
  s.speculation = 11;
  s.max_evaluations = 0;
  const auto resumed = simulated_annealing(judge, b, x0, s);
  CHECK(resumed.resumed);
  require_same(straight, resumed);
  // The stream is part of the problem: a counter checkpoint is refused for mt19937_64.
  s.random_stream = SaRandomStream::mt19937_64;
  s.speculation = 1;
  CHECK_THROWS_WITH(simulated_annealing(judge, b, x0, s), Contains("random_stream"));
  std::filesystem::remove(path);
}

TEST_CASE("SA: the mt19937_64 stream of fesarm before issue 27 stays available, without speculation",
          "[optimisation][sa][speculation]") {
  const Bounds b = box(2, -10, 10);
  const Eigen::Vector2d x0(2.354471, -0.319186);
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  s.random_stream = SaRandomStream::mt19937_64;
  const auto mt = simulated_annealing(judge, b, x0, s);
  s.random_stream = SaRandomStream::counter;
  const auto counter = simulated_annealing(judge, b, x0, s);
  CHECK_FALSE(same_bits(mt.x, counter.x));  // two different streams
  // Its checkpoints have no random_stream field, as before (old ones resume).
  const std::string path = fesarm::test::temp_path("mt.ckpt");
  s.random_stream = SaRandomStream::mt19937_64;
  s.checkpoint.path = path;
  s.max_evaluations = 50;
  simulated_annealing(judge, b, x0, s);
  CHECK(read_file(path).find("random_stream") == std::string::npos);
  s.max_evaluations = 0;
  require_same(mt, simulated_annealing(judge, b, x0, s));
  std::filesystem::remove(path);
  // Speculation needs the counter stream.
  s.speculation = 2;
  CHECK_THROWS_AS(validate(s, 2), InvalidSetting);
  CHECK_THROWS_WITH(validate(s, 2), Contains("speculation"));
  s.speculation = 0;
  s.random_stream = SaRandomStream::counter;
  CHECK_THROWS_WITH(validate(s, 2), Contains("speculation must be >= 1"));
  CHECK(sa_random_stream_from_string("counter") == SaRandomStream::counter);
  CHECK_THROWS_WITH(sa_random_stream_from_string("ranmar"), Contains("ranmar"));
}

TEST_CASE("SA: both streams reach the Judge optimum on every seed", "[optimisation][sa][speculation]") {
  // The new stream changes trajectories, not what SA finds.
  SimulatedAnnealingSettings s;
  s.initial_temperature = 5.0;
  s.rt = 0.5;
  s.stop_rule = SaStopRule::goffe_eps;
  s.initial_step = Eigen::Vector2d(1.0, 1.0);
  s.max_evaluations = 100000;
  for (SaRandomStream stream : {SaRandomStream::counter, SaRandomStream::mt19937_64})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      s.random_stream = stream;
      s.seed = seed;
      const auto r = simulated_annealing(judge, box(2, -10, 10), Eigen::Vector2d(2.354471, -0.319186), s);
      INFO(to_string(stream) << " seed " << seed);
      CHECK(r.f == Approx(16.0817).margin(1e-4));
    }
}

TEST_CASE("batch evaluator on threads: results in order, the lowest failing job's error", "[optimisation][batch]") {
  const auto square = [](const JobInput& x) {
    if (x[0] == 13.0 || x[0] == 17.0) throw std::runtime_error("job " + std::to_string(static_cast<int>(x[0])));
    return JobOutput{x[0] * x[0], -x[0]};
  };
  for (int threads : {1, 2, 3}) {
    const auto e = make_thread_evaluator(square, threads);
    CHECK(e->ranks() == 1);
    CHECK(e->workers() == threads);
    std::vector<JobInput> in;
    for (int i = 0; i < 12; ++i) in.push_back({static_cast<double>(i)});
    const auto out = e->map(in);
    REQUIRE(out.size() == 12);
    for (int i = 0; i < 12; ++i) CHECK(out[static_cast<std::size_t>(i)] == JobOutput{double(i * i), double(-i)});
    for (int i = 12; i < 20; ++i) in.push_back({static_cast<double>(i)});
    CHECK_THROWS_WITH(e->map(in), "job 13");
    CHECK(e->map({}).empty());
  }
}
