// Seed agreement (Jagodnik 2010 §2.3.1, §3.1): every run compared with the
// best run of its controller, with the paper's "largest difference between
// corresponding gains".
#include <catch2/catch.hpp>

#include <cmath>

#include "studies/jagodnik2010/seed_agreement.h"

using fesarm::SeedRun;

namespace {
Eigen::MatrixXd gains(std::initializer_list<double> values) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, 4);
  int i = 0;
  for (double v : values) g(i++) = v;
  return g;
}
}  // namespace

TEST_CASE("seed agreement compares each run with the best of its controller", "[jagodnik][seeds]") {
  // Controller 16: seed 2 is the best; seed 1 differs by 10 % in one gain
  // (0.55 against 0.5) and by 0.01 in another (1.01 against 1.0). The other
  // entries are structural zeros and must not count.
  const std::vector<SeedRun> runs = {
      {"16", 1, 14.2, gains({1.01, 0.55})},
      {"16", 2, 14.0, gains({1.0, 0.5})},
      {"2", 1, 14.6, gains({0.9, 0.1})},
  };
  const auto rows = fesarm::seed_agreement(runs);
  REQUIRE(rows.size() == 3);
  CHECK_FALSE(rows[0].is_best);
  CHECK(rows[1].is_best);
  CHECK(rows[2].is_best);  // alone in its controller
  CHECK(rows[0].cost_above_best_relative == Approx(0.2 / 14.0));
  CHECK(rows[0].max_gain_difference == Approx(0.05));
  CHECK(rows[0].largest_gain_difference_percent == Approx(10.0));
  CHECK(rows[0].gain_difference_relative == Approx(std::hypot(0.01, 0.05) / std::hypot(1.0, 0.5)));
  CHECK(rows[1].largest_gain_difference_percent == 0.0);
  CHECK(rows[1].cost_above_best_relative == 0.0);

  const std::string md = fesarm::seed_agreement_markdown(rows);
  CHECK_THAT(md, Catch::Contains("| 16 | 2 (best) |"));
  CHECK_THAT(md, Catch::Contains("10.00 | 12.01 |"));  // ours beside the paper's 16-parameter value
  CHECK_THAT(md, !Catch::Contains("| 2 | 1"));          // a single run has nothing to agree with

  const std::string csv = fesarm::seed_agreement_csv(rows);
  CHECK_THAT(csv, Catch::StartsWith("controller,seed,best,cost,"));
  CHECK_THAT(csv, Catch::Contains("16,1,false,14.200000,"));
  CHECK_THAT(csv, Catch::Contains("10.000000,12.01\n"));
}

TEST_CASE("seed agreement: no pair, a gain the best has at zero, and mismatched sizes", "[jagodnik][seeds][bad-input]") {
  CHECK(fesarm::seed_agreement_markdown(fesarm::seed_agreement({{"24", 1, 13.9, gains({1.0})}})).empty());

  // A gain zero in the best run but not in the other has no finite relative difference.
  const auto rows = fesarm::seed_agreement({{"24", 1, 13.9, gains({1.0, 0.0})}, {"24", 2, 14.0, gains({1.0, 0.2})}});
  CHECK(std::isinf(rows[1].largest_gain_difference_percent));
  CHECK(rows[1].max_gain_difference == Approx(0.2));

  CHECK_THROWS_WITH(fesarm::seed_agreement({{"24", 1, 13.9, gains({1.0})}, {"24", 2, 14.0, Eigen::MatrixXd::Zero(2, 2)}}),
                    Catch::Contains("controller 24") && Catch::Contains("different sizes"));
}
