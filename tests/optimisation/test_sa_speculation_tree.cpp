// Tree speculation of simulated annealing: a round evaluates the most
// probable nodes of the accept/reject tree and takes every evaluated node on
// the realised path. Same trajectory, evaluation count, checkpoints and
// result as one trial at a time, for every budget, mode and thread count.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <queue>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/atomic_file.h"
#include "interrupting_objective.h"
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

// Rastrigin with a hole: NaN for x_0 > 3.5 (non-finite trials are rejected,
// also while speculating).
double rastrigin_with_hole(const Eigen::VectorXd& x) {
  return x[0] > 3.5 ? std::numeric_limits<double>::quiet_NaN() : rastrigin(x);
}

// Every point the run evaluates, in order, and the accepted trial points
// (the trajectory) as seen from the progress of f: recorded by a batch objective.
struct Recorder {
  Objective f;
  std::vector<Eigen::VectorXd> asked;
  BatchObjective batch() {
    return [this](const std::vector<Eigen::VectorXd>& xs) {
      std::vector<double> v;
      for (const auto& x : xs) {
        asked.push_back(x);
        v.push_back(f(x));
      }
      return v;
    };
  }
};

// The trajectory: the temperature, best f and evaluation count at the end of each temperature.
struct Trajectory {
  std::vector<double> t, best_f;
  std::vector<long> evaluations;
  bool operator==(const Trajectory& o) const {
    return t == o.t && evaluations == o.evaluations &&
           std::memcmp(best_f.data(), o.best_f.data(), sizeof(double) * best_f.size()) == 0 &&
           best_f.size() == o.best_f.size();
  }
};

SimulatedAnnealingResult run(const BatchObjective& f, const Bounds& b, const Eigen::VectorXd& x0,
                             SimulatedAnnealingSettings s, Trajectory* trajectory) {
  s.progress = [trajectory](const OptimiserProgress& p) {
    trajectory->t.push_back(p.temperature);
    trajectory->best_f.push_back(p.best_f);
    trajectory->evaluations.push_back(p.evaluations);
  };
  return simulated_annealing_batch(f, b, x0, s);
}

// The expected number of trials a round takes when the tree is chosen by
// path probability p^a (1-p)^r and every trial is accepted with
// probability p: the sum of the chosen nodes' probabilities (an unbounded
// binary tree, best-first; bench/scaleout_model.py computes the same).
double expected_path_length(long budget, double p) {
  std::priority_queue<double> frontier;
  frontier.push(1.0);
  double sum = 0.0;
  for (long i = 0; i < budget; ++i) {
    const double q = frontier.top();
    frontier.pop();
    sum += q;
    frontier.push(q * p);
    frontier.push(q * (1.0 - p));
  }
  return sum;
}

}  // namespace

TEST_CASE("SA tree speculation: every budget gives the run of one trial at a time, bit for bit",
          "[optimisation][sa][speculation]") {
  struct Case {
    const char* name;
    Objective f;
    Bounds b;
    Eigen::VectorXd x0;
    SaStopRule rule;
    long max_evaluations;
  };
  const std::vector<Case> cases{
      {"rastrigin 3, T_min", rastrigin, box(3, -5.12, 5.12), Eigen::Vector3d(3.0, -3.5, 2.0),
       SaStopRule::min_temperature, 0},
      {"rastrigin with a NaN hole, Goffe's EPS rule", rastrigin_with_hole, box(3, -5.12, 5.12),
       Eigen::Vector3d(3.0, -3.5, 2.0), SaStopRule::either, 0},
      {"Judge, max_evaluations 333", judge, box(2, -10, 10), Eigen::Vector2d(2.354471, -0.319186),
       SaStopRule::min_temperature, 333},
  };
  for (const auto& c : cases)
  for (std::uint64_t seed : {17, 5, 2}) {
    INFO(c.name << ", seed " << seed);
    SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
    s.seed = seed;
    s.stop_rule = c.rule;
    s.eps = 1e-3;
    s.max_evaluations = c.max_evaluations;
    Recorder seq{c.f, {}};
    Trajectory seq_trajectory;
    const auto sequential = run(seq.batch(), c.b, c.x0, s, &seq_trajectory);
    REQUIRE(sequential.session_rounds == sequential.evaluations);
    if (c.max_evaluations > 0) REQUIRE(sequential.evaluations == c.max_evaluations);
    double linear_per_round = 0.0;
    for (SaSpeculationMode mode : {SaSpeculationMode::linear, SaSpeculationMode::tree})
      for (int budget : {2, 3, 5, 8, 21, 64}) {
        INFO(to_string(mode) << " speculation " << budget);
        s.speculation = budget;
        s.speculation_mode = mode;
        Recorder rec{c.f, {}};
        Trajectory trajectory;
        const auto r = run(rec.batch(), c.b, c.x0, s, &trajectory);
        require_same(sequential, r);
        REQUIRE(trajectory == seq_trajectory);
        CHECK(r.session_objective_calls == static_cast<long>(rec.asked.size()));
        CHECK(r.session_objective_calls <= r.session_rounds * budget);
        // The sequential points are among those asked for, in order.
        std::size_t j = 0;
        for (const auto& p : rec.asked)
          if (j < seq.asked.size() && same_bits(p, seq.asked[j])) ++j;
        CHECK(j == seq.asked.size());
        const double per_round = static_cast<double>(r.evaluations) / static_cast<double>(r.session_rounds);
        if (budget == 21 && mode == SaSpeculationMode::linear) linear_per_round = per_round;
        if (budget == 21 && mode == SaSpeculationMode::tree) CHECK(per_round > 1.5 * linear_per_round);
      }
  }
}

TEST_CASE("SA tree speculation: 1 and 2 threads, the same run", "[optimisation][sa][speculation]") {
  const Bounds b = box(4, -5.12, 5.12);
  const Eigen::Vector4d x0(3.0, -3.5, 2.0, 1.0);
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  const auto sequential = simulated_annealing(rastrigin, b, x0, s);
  for (int threads : {1, 2})
    for (int budget : {4, 13}) {
      INFO(threads << " threads, speculation " << budget);
      s.speculation = budget;
      require_same(sequential, simulated_annealing_batch(make_parallel_batch_objective(rastrigin, threads), b, x0, s));
    }
}

TEST_CASE("SA tree speculation: trials per round as the tree model predicts", "[optimisation][sa][speculation]") {
  // Best-first by p^a (1-p)^r with p ~ 0.5 is nearly a complete binary tree:
  // ~log2(b + 1) trials per round against (1 - (1-p)^b)/p <= 2 for the chain.
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  s.ns = 10;
  s.nt = 5;
  for (int budget : {4, 16, 64}) {
    INFO("speculation " << budget);
    s.speculation = budget;
    const auto r = simulated_annealing(rastrigin, box(3, -5.12, 5.12), Eigen::Vector3d(3.0, -3.5, 2.0), s);
    const double p = static_cast<double>(r.accepted) / static_cast<double>(r.evaluations);
    const double per_round = static_cast<double>(r.evaluations) / static_cast<double>(r.session_rounds);
    INFO("acceptance " << p << ", trials per round " << per_round << ", model "
                       << expected_path_length(budget, p));
    CHECK(p > 0.3);
    CHECK(p < 0.7);
    // The model ignores the cuts at the ends of temperatures and the
    // per-trial variation of the acceptance probability.
    CHECK(per_round == Approx(expected_path_length(budget, p)).epsilon(0.15));
  }
}

TEST_CASE("SA tree speculation: checkpoints and resume across budgets and modes, bit-identical",
          "[optimisation][sa][speculation]") {
  const Bounds b = box(2, -10, 10);
  const Eigen::Vector2d x0(2.354471, -0.319186);
  SimulatedAnnealingSettings s = fesarm::test::speculation_schedule();
  const auto straight = simulated_annealing(judge, b, x0, s);
  const std::string path = fesarm::test::temp_path("tree.ckpt");
  s.checkpoint.path = path;
  // The checkpoint at a max_evaluations stop is the same file for every budget.
  for (long stop_at : {1L, 2L, 57L, straight.evaluations / 2}) {
    INFO("max_evaluations " << stop_at);
    s.max_evaluations = stop_at;
    std::string reference;
    for (int budget : {1, 6, 40}) {
      std::filesystem::remove(path);
      s.speculation = budget;
      const auto r = simulated_annealing(judge, b, x0, s);
      REQUIRE(r.evaluations == stop_at);
      if (budget == 1)
        reference = read_file(path);
      else
        REQUIRE(read_file(path) == reference);
    }
  }
  // Written by a tree of 7, finished by a chain of 3, then by a tree of 30.
  std::filesystem::remove(path);
  s.speculation = 7;
  s.max_evaluations = straight.evaluations / 3;
  simulated_annealing(judge, b, x0, s);
  s.speculation = 3;
  s.speculation_mode = SaSpeculationMode::linear;
  s.max_evaluations = 2 * straight.evaluations / 3;
  simulated_annealing(judge, b, x0, s);
  s.speculation = 30;
  s.speculation_mode = SaSpeculationMode::tree;
  s.max_evaluations = 0;
  const auto resumed = simulated_annealing(judge, b, x0, s);
  CHECK(resumed.resumed);
  require_same(straight, resumed);
  // Interrupted in the middle of a round (the objective throws while a stop
  // is requested), resumed with another budget.
  std::filesystem::remove(path);
  fesarm::test::InterruptingObjective stopper{judge, 200};
  s.speculation = 9;
  s.stop_requested = [&stopper] { return stopper.stop; };
  const auto interrupted = simulated_annealing(std::ref(stopper), b, x0, s);
  REQUIRE(interrupted.stop_reason == StopReason::interrupted);
  s.stop_requested = nullptr;
  s.speculation = 17;
  require_same(straight, simulated_annealing(judge, b, x0, s));
  std::filesystem::remove(path);
}

TEST_CASE("SA speculation mode: names", "[optimisation][sa][speculation]") {
  CHECK(sa_speculation_mode_from_string("tree") == SaSpeculationMode::tree);
  CHECK(sa_speculation_mode_from_string("linear") == SaSpeculationMode::linear);
  CHECK(to_string(SaSpeculationMode::tree) == "tree");
  CHECK_THROWS_WITH(sa_speculation_mode_from_string("bushy"), Contains("bushy") && Contains("tree or linear"));
  CHECK(SimulatedAnnealingSettings{}.speculation_mode == SaSpeculationMode::tree);
}
