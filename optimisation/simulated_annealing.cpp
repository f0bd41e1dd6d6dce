#include "optimisation/simulated_annealing.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/atomic_file.h"
#include "optimisation/random.h"
#include "optimisation/sa_speculation.h"
#include "optimisation/sa_step.h"

namespace fesarm {

namespace {

using namespace sa_detail;

constexpr const char* kAlgorithm = "simulated_annealing";
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}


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
