#include "optimisation/simulated_annealing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

#include "engine/atomic_file.h"
#include "optimisation/counter_random.h"
#include "optimisation/random.h"

namespace fesarm {

namespace {

constexpr const char* kAlgorithm = "simulated_annealing";
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The complete state of a run between two evaluations. Everything the
// continuation depends on is here, and all of it goes into the checkpoint.
struct SaState {
  Rng rng;
  bool initialised = false;        // f(x0) evaluated
  bool finished = false;           // a stop rule of the algorithm fired
  StopReason finish_reason = StopReason::min_temperature;
  double t = 0.0;                  // temperature in use
  long temperatures_done = 0;
  int m = 0, j = 0, h = 0;         // position of the next trial: NT loop, NS loop, coordinate
  Eigen::VectorXd x, xopt, vm;
  double f = 0.0, fopt = 0.0;
  std::vector<double> fstar;       // final f of the last NEPS temperatures (Goffe FSTAR)
  std::vector<long long> nacp;     // accepted trials per coordinate since the last VM update
  long evaluations = 0, accepted = 0, out_of_bounds = 0, nonfinite = 0;
};

Fingerprint make_fingerprint(const Bounds& b, const Eigen::VectorXd& x0, const Eigen::VectorXd& vm0,
                             const SimulatedAnnealingSettings& s) {
  return {
      {"problem_name", s.problem_name},
      {"dimension", std::to_string(b.dimension())},
      {"lower", format_vector(b.lower)},
      {"upper", format_vector(b.upper)},
      {"x0", format_vector(x0)},
      {"seed", std::to_string(s.seed)},
      {"ns", std::to_string(s.ns)},
      {"nt", std::to_string(s.nt)},
      {"rt", format_double(s.rt)},
      {"initial_temperature", format_double(s.initial_temperature)},
      {"step_adjust_c", format_double(s.step_adjust_c)},
      {"initial_step", format_vector(vm0)},
      {"stop_rule", to_string(s.stop_rule)},
      {"min_temperature", format_double(s.min_temperature)},
      {"eps", format_double(s.eps)},
      {"neps", std::to_string(s.neps)},
  };
}

Fingerprint make_fingerprint_with_stream(const Bounds& b, const Eigen::VectorXd& x0,
                                         const Eigen::VectorXd& vm0, const SimulatedAnnealingSettings& s) {
  Fingerprint fp = make_fingerprint(b, x0, vm0, s);
  // Checkpoints of fesarm before issue 27 (mt19937_64 only) have no such field and
  // still resume with random_stream = mt19937_64.
  if (s.random_stream != SaRandomStream::mt19937_64) fp.emplace_back("random_stream", to_string(s.random_stream));
  return fp;
}

std::string checkpoint_text(const SaState& st, const Fingerprint& fp) {
  CheckpointWriter w(kAlgorithm);
  w.add_fingerprint(fp);
  w.add("state.status", std::string(st.finished ? "finished" : "running"));
  w.add("state.finish_reason", to_string(st.finish_reason));
  w.add("state.initialised", static_cast<long long>(st.initialised));
  w.add("state.temperature", st.t);
  w.add("state.temperatures_done", static_cast<long long>(st.temperatures_done));
  w.add("state.position", std::vector<long long>{st.m, st.j, st.h});
  w.add("state.x", st.x);
  w.add("state.f", st.f);
  w.add("state.xopt", st.xopt);
  w.add("state.fopt", st.fopt);
  w.add("state.vm", st.vm);
  w.add("state.fstar", Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                           st.fstar.data(), static_cast<Eigen::Index>(st.fstar.size()))));
  w.add("state.nacp", st.nacp);
  w.add("state.evaluations", static_cast<long long>(st.evaluations));
  w.add("state.accepted", static_cast<long long>(st.accepted));
  w.add("state.out_of_bounds", static_cast<long long>(st.out_of_bounds));
  w.add("state.nonfinite", static_cast<long long>(st.nonfinite));
  w.add("state.rng", rng_to_text(st.rng));
  return w.text();
}

SaState read_checkpoint(const CheckpointReader& r, int n, int neps) {
  SaState st;
  const RunStatus status = read_run_status(r);
  st.finished = status.finished;
  st.finish_reason = status.finish_reason;
  st.initialised = r.get_int("state.initialised") != 0;
  st.t = r.get_double("state.temperature");
  st.temperatures_done = static_cast<long>(r.get_int("state.temperatures_done"));
  const auto pos = r.get_ints("state.position", 3);
  st.m = static_cast<int>(pos[0]);
  st.j = static_cast<int>(pos[1]);
  st.h = static_cast<int>(pos[2]);
  if (pos[2] < 0 || pos[2] >= n || pos[0] < 0 || pos[1] < 0)
    throw CheckpointError("checkpoint '" + r.path() + "': field 'state.position' is out of range");
  st.x = r.get_vector("state.x", n);
  st.f = r.get_double("state.f");
  st.xopt = r.get_vector("state.xopt", n);
  st.fopt = r.get_double("state.fopt");
  st.vm = r.get_vector("state.vm", n);
  const Eigen::VectorXd fstar = r.get_vector("state.fstar", neps);
  st.fstar.assign(fstar.data(), fstar.data() + fstar.size());
  st.nacp = r.get_ints("state.nacp", static_cast<std::size_t>(n));
  st.evaluations = static_cast<long>(r.get_int("state.evaluations"));
  st.accepted = static_cast<long>(r.get_int("state.accepted"));
  st.out_of_bounds = static_cast<long>(r.get_int("state.out_of_bounds"));
  st.nonfinite = static_cast<long>(r.get_int("state.nonfinite"));
  try {
    st.rng = rng_from_text(r.get_string("state.rng"));
  } catch (const std::invalid_argument& e) {
    throw CheckpointError("checkpoint '" + r.path() + "': field 'state.rng' is malformed: " +
                          e.what());
  }
  return st;
}

double count_evaluation(double v, SaState& st) {
  ++st.evaluations;
  if (!std::isfinite(v)) {
    ++st.nonfinite;
    v = std::numeric_limits<double>::infinity();
  }
  return v;
}

// Draw `which` (0: the step, 1: the redraw of an out-of-bounds trial, 2: the
// Metropolis uniform) of the trial about to be evaluated. The counter stream
// keys it by (seed, trial index = evaluations so far), so the draws of a
// trial do not depend on those before it; mt19937_64 draws in sequence.
double draw01(SaState& st, const SimulatedAnnealingSettings& s, std::uint32_t which) {
  if (s.random_stream == SaRandomStream::counter)
    return counter_uniform01(s.seed, static_cast<std::uint64_t>(st.evaluations), which);
  return uniform01(st.rng);
}
// End of one temperature: Goffe's stop test, T <- RT T, restart from the best.
void end_temperature(SaState& st, const SimulatedAnnealingSettings& s) {
  const int neps = s.neps;
  st.fstar[0] = st.f;
  // Goffe (SIMANN, minimisation): quit if f - fopt <= EPS and |f - fstar_i| <= EPS
  // for all i. Written so that NaN differences (inf - inf) never quit.
  bool quit = st.f - st.fopt <= s.eps;
  for (int i = 0; i < neps; ++i)
    if (!(std::fabs(st.f - st.fstar[i]) <= s.eps)) quit = false;
  ++st.temperatures_done;
  if (quit && s.stop_rule != SaStopRule::min_temperature) {
    st.finished = true;
    st.finish_reason = StopReason::goffe_eps;
    st.x = st.xopt;
    st.f = st.fopt;
    return;
  }
  st.t = s.rt * st.t;
  for (int i = neps - 1; i >= 1; --i) st.fstar[i] = st.fstar[i - 1];
  st.f = st.fopt;
  st.x = st.xopt;
  if (s.stop_rule != SaStopRule::goffe_eps && st.t < s.min_temperature) {
    st.finished = true;
    st.finish_reason = StopReason::min_temperature;
  }
}

// The trial point at the current position: x with coordinate h moved by
// U(-1, 1) VM_h, redrawn inside the bounds if outside.
Eigen::VectorXd propose(const Bounds& b, const SimulatedAnnealingSettings& s, SaState& st) {
  const int h = st.h;
  Eigen::VectorXd xp = st.x;
  xp[h] = st.x[h] + (2.0 * draw01(st, s, 0) - 1.0) * st.vm[h];  // Goffe: RANMAR()*2 - 1
  if (xp[h] < b.lower[h] || xp[h] > b.upper[h]) {
    xp[h] = b.lower[h] + (b.upper[h] - b.lower[h]) * draw01(st, s, 1);
    ++st.out_of_bounds;
  }
  return xp;
}

// The bookkeeping once the fate of the trial xp = propose(...) is known
// (accepted, with its counted value fp): best point, loop position, step
// lengths, end of temperature. Returns true if it completed a temperature.
// `known_f` false is the speculation tree's hypothetical acceptance: f' is
// not known yet, so the best point is left alone (the tree never uses a
// state that depends on it).
bool advance(bool accept, double fp, const Eigen::VectorXd& xp, const Bounds& b,
             const SimulatedAnnealingSettings& s, SaState& st, bool known_f = true) {
  const int n = b.dimension();
  const int h = st.h;
  if (accept) {
    st.x = xp;
    st.f = fp;
    ++st.accepted;
    ++st.nacp[static_cast<std::size_t>(h)];
    if (known_f && fp < st.fopt) {
      st.xopt = xp;
      st.fopt = fp;
    }
  }
  // Advance the loop position (h over coordinates, j over NS, m over NT).
  if (++st.h < n) return false;
  st.h = 0;
  if (++st.j < s.ns) return false;
  st.j = 0;
  // Step-length adjustment (Corana et al. 1987 eq. 2; Goffe's VM <= UB - LB).
  for (int i = 0; i < n; ++i) {
    const double ratio = static_cast<double>(st.nacp[static_cast<std::size_t>(i)]) / s.ns;
    if (ratio > 0.6)
      st.vm[i] = st.vm[i] * (1.0 + s.step_adjust_c * (ratio - 0.6) / 0.4);
    else if (ratio < 0.4)
      st.vm[i] = st.vm[i] / (1.0 + s.step_adjust_c * ((0.4 - ratio) / 0.4));
    if (st.vm[i] > b.upper[i] - b.lower[i]) st.vm[i] = b.upper[i] - b.lower[i];
    st.nacp[static_cast<std::size_t>(i)] = 0;
  }
  if (++st.m < s.nt) return false;
  st.m = 0;
  end_temperature(st, s);
  return true;
}

// The bookkeeping after the trial xp = propose(...) was evaluated to fp:
// acceptance, then advance(). Returns true if it completed a temperature;
// *accepted tells whether xp was taken.
bool conclude(double fp, const Eigen::VectorXd& xp, const Bounds& b, const SimulatedAnnealingSettings& s,
              SaState& st, bool* accepted) {
  bool accept;
  if (std::isfinite(fp) && fp <= st.f) {
    accept = true;
  } else {
    // Metropolis criterion for an uphill move, exp(-(f' - f)/T).
    const double pp = draw01(st, s, 2);
    const double p = std::isfinite(fp) ? std::exp(-(fp - st.f) / st.t) : 0.0;
    accept = pp < p;
  }
  fp = count_evaluation(fp, st);
  *accepted = accept;
  return advance(accept, fp, xp, b, s, st);
}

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

// The nodes to evaluate this round: at most `budget`, none at depth >=
// `max_depth` (max_evaluations). Tree mode takes them best-first by path
// probability (ties: the earlier offered, i.e. shallower and rejection
// first); the set is a subtree containing node 0, since a child is never
// more probable than its parent. Linear mode takes the all-rejected chain.
std::vector<SpeculationNode> speculate(const Bounds& b, const SimulatedAnnealingSettings& s, const SaState& st,
                                       long budget, long max_depth) {
  std::vector<SpeculationNode> nodes;
  nodes.reserve(static_cast<std::size_t>(std::min(budget, 1L << 16)));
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

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  return true;
}

SimulatedAnnealingResult make_result(const SaState& st, StopReason reason, bool resumed,
                                     long session_evaluations, double wall_s) {
  SimulatedAnnealingResult r;
  r.x = st.xopt;
  r.f = st.initialised ? st.fopt : std::numeric_limits<double>::infinity();
  r.evaluations = st.evaluations;
  r.session_evaluations = session_evaluations;
  r.nonfinite_evaluations = st.nonfinite;
  r.steps = st.temperatures_done;
  r.stop_reason = reason;
  r.resumed = resumed;
  r.session_wall_time_s = wall_s;
  r.step_lengths = st.vm;
  r.temperature = st.t;
  r.accepted = st.accepted;
  r.out_of_bounds = st.out_of_bounds;
  return r;
}

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace

std::string to_string(SaStopRule rule) {
  switch (rule) {
    case SaStopRule::min_temperature: return "min_temperature";
    case SaStopRule::goffe_eps: return "goffe_eps";
    case SaStopRule::either: return "either";
  }
  return "?";
}

SaStopRule sa_stop_rule_from_string(const std::string& name) {
  for (SaStopRule r : {SaStopRule::min_temperature, SaStopRule::goffe_eps, SaStopRule::either})
    if (to_string(r) == name) return r;
  throw std::invalid_argument("unknown SA stop rule '" + name +
                              "' (expected min_temperature, goffe_eps or either)");
}

std::string to_string(SaRandomStream stream) {
  return stream == SaRandomStream::counter ? "counter" : "mt19937_64";
}

SaRandomStream sa_random_stream_from_string(const std::string& name) {
  for (SaRandomStream r : {SaRandomStream::counter, SaRandomStream::mt19937_64})
    if (to_string(r) == name) return r;
  throw std::invalid_argument("unknown SA random stream '" + name + "' (expected counter or mt19937_64)");
}

std::string to_string(SaSpeculationMode mode) { return mode == SaSpeculationMode::tree ? "tree" : "linear"; }

SaSpeculationMode sa_speculation_mode_from_string(const std::string& name) {
  for (SaSpeculationMode m : {SaSpeculationMode::tree, SaSpeculationMode::linear})
    if (to_string(m) == name) return m;
  throw std::invalid_argument("unknown SA speculation mode '" + name + "' (expected tree or linear)");
}

long sa_temperature_count(double t0, double rt, double t_min) {
  long count = 1;
  double t = t0;
  // Exact up to 10^7 temperatures; beyond (RT within ~1e-6 of 1, a run of
  // years) the closed form, so that an ETA never takes longer than the run.
  constexpr long kExactCount = 10000000;
  while (count < kExactCount) {
    t = rt * t;
    if (t < t_min) return count;
    ++count;
  }
  const double estimate = 1.0 + std::ceil(std::log(t_min / t0) / std::log(rt));
  return estimate < 9.0e18 ? static_cast<long>(estimate) : std::numeric_limits<long>::max();
}

void validate(const SimulatedAnnealingSettings& s, int n) {
  auto bad = [](const char* setting, const std::string& what) {
    throw InvalidSetting(setting, "simulated annealing: " + what);
  };
  if (s.ns < 1) bad("ns", "ns must be >= 1");
  if (s.nt < 1) bad("nt", "nt must be >= 1");
  if (!(s.rt > 0.0 && s.rt < 1.0)) {
    char rt[32];
    std::snprintf(rt, sizeof rt, "%.17g", s.rt);
    bad("rt", "rt = " + std::string(rt) + ": must be in (0, 1)");
  }
  if (!(s.initial_temperature > 0.0) || !std::isfinite(s.initial_temperature))
    bad("initial_temperature", "initial_temperature must be positive and finite (Goffe IER = 3)");
  if (!(s.step_adjust_c > 0.0) || !std::isfinite(s.step_adjust_c)) bad("step_adjust_c", "step_adjust_c must be > 0");
  if (s.initial_step.size() != 0) {
    if (s.initial_step.size() != n)
      bad("initial_step", "initial_step has " + std::to_string(s.initial_step.size()) + " entries, the problem " +
                              std::to_string(n));
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(s.initial_step[i] > 0.0) || !std::isfinite(s.initial_step[i]))
        bad("initial_step", "initial_step[" + std::to_string(i) + "] must be positive");
  }
  if (s.stop_rule != SaStopRule::goffe_eps && !(s.min_temperature > 0.0))
    bad("min_temperature", "min_temperature must be > 0");
  if (!(s.eps >= 0.0)) bad("eps", "eps must be >= 0");
  if (s.neps < 1) bad("neps", "neps must be >= 1");
  if (s.speculation < 1) bad("speculation", "speculation must be >= 1");
  if (s.speculation > 1 && s.random_stream != SaRandomStream::counter)
    bad("speculation", "speculation > 1 needs random_stream = counter (mt19937_64 draws depend on earlier trials)");
  if (s.max_evaluations < 0) bad("max_evaluations", "max_evaluations must be >= 0 (0 = no limit)");
  if (s.problem_name.find_first_of("\n\r") != std::string::npos) bad("problem_name", "problem_name must be one line");
  validate(s.checkpoint);
}

SimulatedAnnealingResult simulated_annealing(const Objective& fn, const Bounds& bounds,
                                             const Eigen::VectorXd& x0,
                                             const SimulatedAnnealingSettings& s) {
  if (!fn) throw std::invalid_argument("simulated annealing: empty objective");
  return simulated_annealing_batch(
      [&fn](const std::vector<Eigen::VectorXd>& xs) {
        std::vector<double> f;
        f.reserve(xs.size());
        for (const auto& x : xs) f.push_back(fn(x));
        return f;
      },
      bounds, x0, s);
}

SimulatedAnnealingResult simulated_annealing_batch(const BatchObjective& fn, const Bounds& bounds,
                                                   const Eigen::VectorXd& x0,
                                                   const SimulatedAnnealingSettings& s) {
  validate_point_in(bounds, x0, "simulated annealing: x0");
  const int n = bounds.dimension();
  validate(s, n);
  if (!fn) throw std::invalid_argument("simulated annealing: empty objective");

  Eigen::VectorXd vm0 = s.initial_step.size() ? s.initial_step : bounds.width();
  vm0 = vm0.cwiseMin(bounds.width());
  const Fingerprint fingerprint = make_fingerprint_with_stream(bounds, x0, vm0, s);
  const std::string& path = s.checkpoint.path;

  SaState st;
  bool resumed = false;
  if (!path.empty() && s.checkpoint.resume && file_exists(path)) {
    const CheckpointReader reader = CheckpointReader::from_file(path, kAlgorithm);
    // mt19937_64 runs have no random_stream field (as in fesarm before issue 27):
    // name the field when a counter-stream checkpoint meets them.
    if (s.random_stream == SaRandomStream::mt19937_64 && reader.has("fingerprint.random_stream"))
      throw CheckpointError("checkpoint '" + path + "' does not match this run: field 'fingerprint.random_stream' is '" +
                            reader.get_string("fingerprint.random_stream") +
                            "' in the file but 'mt19937_64' now (delete the file or restore the original settings)");
    reader.require_fingerprint(fingerprint);
    st = read_checkpoint(reader, n, s.neps);
    resumed = true;
  } else {
    st.rng.seed(s.seed);
    st.t = s.initial_temperature;
    st.x = x0;
    st.xopt = x0;
    st.vm = vm0;
    st.fstar.assign(static_cast<std::size_t>(s.neps), std::numeric_limits<double>::infinity());
    st.nacp.assign(static_cast<std::size_t>(n), 0);
  }

  const auto start = Clock::now();
  auto last_write = start;
  const long evaluations_at_start = st.evaluations;
  long objective_calls = 0;  // this session, discarded speculative trials included
  long rounds = 0;           // calls of fn this session
  auto write = [&]() {
    if (path.empty()) return;
    write_file_atomically(path, checkpoint_text(st, fingerprint));
    last_write = Clock::now();
  };
  auto result = [&](StopReason reason) {
    SimulatedAnnealingResult r = make_result(st, reason, resumed, st.evaluations - evaluations_at_start,
                                             seconds_since(start));
    r.session_objective_calls = objective_calls;
    r.session_rounds = rounds;
    return r;
  };
  if (st.finished) return result(st.finish_reason);

  auto evaluate_batch = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<double> f = fn(xs);
    objective_calls += static_cast<long>(xs.size());
    ++rounds;
    if (f.size() != xs.size())
      throw std::runtime_error("simulated annealing: the batch objective returned " + std::to_string(f.size()) +
                               " values for " + std::to_string(xs.size()) + " points");
    return f;
  };

  const long per_temperature = static_cast<long>(s.nt) * s.ns * n;
  auto report_progress = [&]() {
    OptimiserProgress p;
    p.algorithm = kAlgorithm;
    p.step = st.temperatures_done;
    p.temperature = st.t;
    p.best_f = st.fopt;
    p.evaluations = st.evaluations;
    const double wall = seconds_since(start);
    const long session = st.evaluations - evaluations_at_start;
    p.evaluations_per_s = wall > 0.0 ? session / wall : 0.0;
    double remaining = std::numeric_limits<double>::quiet_NaN();
    if (st.finished)
      remaining = 0.0;
    else if (s.stop_rule != SaStopRule::goffe_eps)
      remaining = static_cast<double>(sa_temperature_count(st.t, s.rt, s.min_temperature)) *
                  static_cast<double>(per_temperature);
    if (s.max_evaluations > 0) {
      const double left = static_cast<double>(s.max_evaluations - st.evaluations);
      remaining = std::isnan(remaining) ? left : std::min(remaining, left);
    }
    p.eta_s = p.evaluations_per_s > 0.0 ? remaining / p.evaluations_per_s
                                        : std::numeric_limits<double>::quiet_NaN();
    s.progress(p);
  };

  while (true) {
    if (s.max_evaluations > 0 && st.evaluations >= s.max_evaluations) {
      write();
      return result(StopReason::max_evaluations);
    }
    if (s.stop_requested && s.stop_requested()) {
      write();
      return result(StopReason::interrupted);
    }
    // The next trials, evaluated at once. An objective that throws while a
    // stop is requested (a simulation that honoured the signal mid-run)
    // counts as interrupted: the state from before them is checkpointed, so
    // the resumed run redoes them and still ends bit-identical.
    std::vector<Eigen::VectorXd> points;
    std::vector<SpeculationNode> tree;
    if (!st.initialised) {
      points.push_back(st.x);
    } else {
      const long max_depth = s.max_evaluations > 0 ? s.max_evaluations - st.evaluations
                                                   : std::numeric_limits<long>::max();
      tree = speculate(bounds, s, st, s.speculation, max_depth);
      points.reserve(tree.size());
      for (const auto& node : tree) points.push_back(node.point);
    }
    std::vector<double> values;
    try {
      values = evaluate_batch(points);
    } catch (...) {
      if (!(s.stop_requested && s.stop_requested())) throw;
      write();
      return result(StopReason::interrupted);
    }
    if (!st.initialised) {
      st.f = count_evaluation(values[0], st);
      st.fopt = st.f;
      st.xopt = st.x;
      st.fstar[0] = st.f;
      st.initialised = true;
      continue;
    }
    // Walk the realised path exactly as the sequential algorithm, one trial
    // at a time, while its next node was evaluated; the evaluations off the
    // path are discarded.
    for (int i = 0; i >= 0;) {
      const SpeculationNode& node = tree[static_cast<std::size_t>(i)];
      const Eigen::VectorXd xp = propose(bounds, s, st);
      if (!same_bits(xp, node.point))
        throw std::logic_error("simulated annealing: speculative trial " + std::to_string(i) +
                               " differs from the sequential one");
      bool accepted = false;
      const bool temperature_done = conclude(values[static_cast<std::size_t>(i)], xp, bounds, s, st, &accepted);
      if (temperature_done && s.progress) report_progress();
      if (st.finished) {
        write();
        return result(st.finish_reason);
      }
      if (temperature_done && s.checkpoint.every_steps > 0 &&
          st.temperatures_done % s.checkpoint.every_steps == 0) {
        write();
      } else if (s.checkpoint.every_s > 0.0 && seconds_since(last_write) >= s.checkpoint.every_s) {
        write();
      }
      i = node.child[accepted ? 1 : 0];
    }
  }
}

}  // namespace fesarm
