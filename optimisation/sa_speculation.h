#pragma once
// Speculation of simulated annealing (issue 27; docs/optimisation.md
// "Random streams and speculation"): which trial points one round evaluates
// at once, as nodes of the accept/reject tree, so that the sequential
// algorithm can then take every evaluated node on its realised path.
// Internal to the optimiser (simulated_annealing.cpp).
#include <vector>

#include <Eigen/Core>

#include "optimisation/sa_step.h"

namespace fesarm::sa_detail {

// One round of speculation: the trial points to evaluate at once, as nodes
// of the accept/reject tree. Node 0 is the next trial from the current
// state; a node's children are the next trial after its own was rejected
// (child[0]) or accepted (child[1]), -1 where not evaluated this round.
struct SpeculationNode {
  SaState st;               // the state before this node's trial, its point proposed
  bool f_unknown = false;   // an accepted trial earlier in the round: f and the best point unknown
  Eigen::VectorXd point;
  double probability = 1.0; // of lying on the realised path, by the round's model
  long depth = 0;
  int child[2] = {-1, -1};
};

// The nodes to evaluate this round: at most `budget`, none at depth >=
// `max_depth` (max_evaluations). Tree mode takes them best-first by path
// probability (ties: the earlier offered, i.e. shallower and rejection
// first); the set is a subtree containing node 0, since a child is never
// more probable than its parent. Linear mode takes the all-rejected chain.
std::vector<SpeculationNode> speculate(const Bounds& b, const SimulatedAnnealingSettings& s, const SaState& st,
                                       long budget, long max_depth);

}  // namespace fesarm::sa_detail
