#pragma once
// Do the optimisation runs of one controller agree? Jagodnik 2010 §2.3.1
// runs simulated annealing twice per structure, from different seeds, to
// check that the optimum found is global: two runs that end at the same cost
// with the same gains found one optimum, not two local ones. Every study with
// two or more seeds reports it (seed_agreement.csv).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fesarm {

// One finished optimisation run, as the study reports it.
struct SeedRun {
  std::string controller;
  std::uint64_t seed = 0;
  double cost = 0.0;        // the study's cost on the training tasks
  Eigen::MatrixXd gains;    // gain matrix G
};

// A run compared with the best (lowest-cost) run of the same controller.
struct SeedAgreement {
  std::string controller;
  std::uint64_t seed = 0;
  bool is_best = false;
  double cost = 0.0;
  double cost_above_best_relative = 0.0;  // (cost − best) / best, ≥ 0
  double max_gain_difference = 0.0;       // max |G − G_best| over all entries
  double gain_difference_relative = 0.0;  // ‖G − G_best‖_F / ‖G_best‖_F
  // The paper's §3.1 measure: the largest difference between corresponding
  // gains, max |G_ij − G_best,ij| / |G_best,ij| × 100, over the entries not
  // zero in both (structural zeros of the 16- and 2-parameter structures are
  // skipped). The paper does not define it further; infinite if G_best,ij = 0
  // where G_ij is not.
  double largest_gain_difference_percent = 0.0;
};

// One row per run, in the order given. Throws std::invalid_argument if two
// runs of a controller have gain matrices of different sizes.
std::vector<SeedAgreement> seed_agreement(const std::vector<SeedRun>& runs);

// CSV: controller,seed,best,cost,cost_above_best_relative,max_gain_difference,
// gain_difference_relative,largest_gain_difference_percent[,REFERENCE]: the
// last column, if `reference` is given, its text for each controller.
std::string seed_agreement_table(const std::vector<SeedAgreement>& rows, const std::string& reference_column = "",
                                 const std::function<std::string(const std::string&)>& reference = nullptr);

}  // namespace fesarm
