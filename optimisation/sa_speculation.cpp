#include "optimisation/sa_speculation.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace fesarm::sa_detail {

namespace {

// The child of `parent` after its trial is rejected or accepted, if the
// sequential state there is known without the round's values: not past the
// end of the run, and no restart from the best point (end of a temperature)
// after a hypothetical acceptance. A rejection is conclude() with f' = inf
// (the Metropolis uniform is keyed by the trial, so nothing else changes);
// an acceptance sets x = the parent's point with f unknown.
bool speculation_child(const SpeculationNode& parent, bool accept, const Bounds& b,
                       const SimulatedAnnealingSettings& s, SpeculationNode* child) {
  child->st = parent.st;
  child->f_unknown = parent.f_unknown || accept;
  child->depth = parent.depth + 1;
  bool temperature_done;
  if (accept) {
    count_evaluation(0.0, child->st);
    temperature_done = advance(true, std::numeric_limits<double>::quiet_NaN(), parent.point, b, s, child->st,
                               /*known_f=*/false);
  } else {
    bool accepted = false;
    temperature_done = conclude(std::numeric_limits<double>::infinity(), parent.point, b, s, child->st, &accepted);
  }
  if (child->st.finished || (temperature_done && child->f_unknown)) return false;
  child->point = propose(b, s, child->st);
  return true;
}

// The run's acceptance ratio so far (Laplace's rule, within [0.05, 0.95]):
// the model of the tree's path probabilities. Any value gives the same
// result; only the share of discarded evaluations depends on it.
double acceptance_estimate(const SaState& st) {
  const double trials = static_cast<double>(std::max(0L, st.evaluations - 1));
  return std::clamp((static_cast<double>(st.accepted) + 1.0) / (trials + 2.0), 0.05, 0.95);
}

}  // namespace

std::vector<SpeculationNode> speculate(const Bounds& b, const SimulatedAnnealingSettings& s, const SaState& st,
                                       long budget, long max_depth) {
  std::vector<SpeculationNode> nodes;
  nodes.reserve(static_cast<std::size_t>(std::min(budget, 4096L)));  // no moves of the states while it grows
  nodes.emplace_back();
  nodes[0].st = st;
  nodes[0].point = propose(b, s, nodes[0].st);
  const double p = acceptance_estimate(st);
  const bool tree = s.speculation_mode == SaSpeculationMode::tree;
  struct Candidate {
    double probability;
    long order;
    int parent, branch;
    bool operator<(const Candidate& o) const {  // std::priority_queue pops the largest
      return probability != o.probability ? probability < o.probability : order > o.order;
    }
  };
  std::priority_queue<Candidate> frontier;
  long offered = 0;
  auto offer_children = [&](int i) {
    const SpeculationNode& node = nodes[static_cast<std::size_t>(i)];
    if (node.depth + 1 >= max_depth) return;
    frontier.push({node.probability * (1.0 - p), offered++, i, 0});
    if (tree) frontier.push({node.probability * p, offered++, i, 1});
  };
  offer_children(0);
  while (static_cast<long>(nodes.size()) < budget && !frontier.empty()) {
    const Candidate c = frontier.top();
    frontier.pop();
    nodes.emplace_back();
    SpeculationNode& child = nodes.back();
    child.probability = c.probability;
    if (!speculation_child(nodes[static_cast<std::size_t>(c.parent)], c.branch == 1, b, s, &child)) {
      nodes.pop_back();
      continue;
    }
    const int i = static_cast<int>(nodes.size()) - 1;
    nodes[static_cast<std::size_t>(c.parent)].child[c.branch] = i;
    offer_children(i);
  }
  return nodes;
}

}  // namespace fesarm::sa_detail
