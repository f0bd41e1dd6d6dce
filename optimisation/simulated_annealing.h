#pragma once
// Simulated annealing of Corana, Marchesi, Martini & Ridella 1987 (ACM TOMS
// 13:262) as modified by Goffe, Ferrier & Rogers 1994 (J. Econometrics
// 60:65, program SIMANN 3.2), for minimisation in a box:
//
//   per temperature T: NT times { NS times { for h = 1..n:
//       x'_h = x_h + U(-1,1) VM_h          (other coordinates unchanged)
//       if x'_h is outside [LB_h, UB_h]: x'_h = LB_h + (UB_h - LB_h) U(0,1)
//       f' = f(x'); accept if f' <= f, else with probability exp(-(f' - f)/T)
//     }
//     then for every h, with r_h = accepted trials of h / NS:
//       r > 0.6: VM_h *= 1 + C (r - 0.6)/0.4;  r < 0.4: VM_h /= 1 + C (0.4 - r)/0.4
//       VM_h = min(VM_h, UB_h - LB_h)
//   }
//   stop test; T <- RT T; restart from the best point found so far.
//
// Stop rules: Jagodnik et al. 2010 (sec. 2.2) stop "when the temperature fell
// below 1e-6": after T <- RT T, stop if T < T_min. Goffe's rule: stop when
// the final f of the last NEPS temperatures and the best f all agree to EPS.
//
// Why not a library: pagmo2 (which has Corana's SA and CMA-ES) is not
// installed, and neither pagmo2's SA nor Simbody's CMAES optimiser can
// checkpoint and resume in the middle of a run; pagmo's SA also does not
// express Goffe's schedule exactly (its own temperature and range-reduction
// scheme, no redraw-and-evaluate of out-of-bounds trials, no NEPS rule). A
// run of the Jagodnik cost takes hours, so this implementation is written
// around an exact, resumable state.
//
// Deviations from SIMANN (all documented in docs/optimisation.md): the
// random numbers are not RANMAR's but a counter-based stream (Philox4x32-10
// keyed by the seed, counter = (trial index, draw); counter_random.h) or,
// as in fesarm before issue 27, std::mt19937_64 in sequence; the evaluation that
// reaches max_evaluations is still used for acceptance and the best point;
// non-finite f is +inf and never accepted.
//
// Speculation (issue 27): SA is sequential, but with the counter stream the
// next k trial points from the current point are known before any of them
// is evaluated (each trial's draws depend only on its index; the loop
// position, VM and the restart at the end of a temperature follow from
// "all rejected"). simulated_annealing_batch() evaluates those k at once,
// takes them in order and discards the evaluations after the first
// acceptance: the trajectory, the result and the checkpoints are those of
// the sequential algorithm, bit for bit, for every k. Corana's step control
// holds the acceptance ratio near 0.4-0.6, so such a linear batch of k yields
// on average (1 - (1-p)^k)/p <= 1/p ~ 2 trials (bench/RESULTS.md).
//
// Tree speculation (the default): a trial's point depends only on its index
// and on the point it starts from, and that point only on which earlier
// trials were accepted. The round therefore evaluates the k nodes of the
// accept/reject tree most likely to lie on the realised path (path
// probability p^accepted (1-p)^rejected, p the run's acceptance ratio so
// far), then walks the realised path and takes every evaluated node on it.
// The tree never continues an "accepted" branch across the end of a
// temperature (the restart point there is the best f, still unknown), nor
// past the end of the run or max_evaluations. With p ~ 0.5 a round yields
// about log2(k + 1) trials instead of <= 2 (docs/optimisation.md).
#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "optimisation/checkpoint.h"
#include "optimisation/problem.h"
#include "optimisation/progress.h"

namespace fesarm {

enum class SaStopRule {
  min_temperature,  // T < min_temperature (Jagodnik 2010); the default
  goffe_eps,        // Goffe's EPS/NEPS rule
  either,           // whichever fires first
};
std::string to_string(SaStopRule rule);
// "min_temperature", "goffe_eps" or "either"; throws std::invalid_argument otherwise.
SaStopRule sa_stop_rule_from_string(const std::string& name);

enum class SaRandomStream {
  counter,     // Philox4x32-10 keyed by (seed, trial): any speculation, same result; the default
  mt19937_64,  // std::mt19937_64 in sequence: the trajectories of fesarm before issue 27; speculation 1 only
};
std::string to_string(SaRandomStream stream);
// "counter" or "mt19937_64"; throws std::invalid_argument otherwise.
SaRandomStream sa_random_stream_from_string(const std::string& name);

enum class SaSpeculationMode {
  tree,    // the most probable nodes of the accept/reject tree; the default
  linear,  // the next k trials as if all were rejected (issue 27's first form)
};
std::string to_string(SaSpeculationMode mode);
// "tree" or "linear"; throws std::invalid_argument otherwise.
SaSpeculationMode sa_speculation_mode_from_string(const std::string& name);

struct SimulatedAnnealingSettings {
  int ns = 20;                  // NS, sweeps between step-length adjustments (Corana: 20)
  int nt = 5;                   // NT, step adjustments per temperature; NS NT = 100 sweeps (Jagodnik)
  double rt = 0.9;              // RT, temperature factor (Jagodnik 2010; Corana suggest 0.85)
  // T0. A choice (REFERENCE sec. 2): Goffe's advice is a T0 at which the step
  // lengths VM, once adapted, span the region of interest; find it with a
  // trial run at RT = 1.5 from T = 1. 5.0 is the value of Goffe's Judge
  // example driver; with RT = 0.9 and T_min = 1e-6 it gives 147 temperatures.
  double initial_temperature = 5.0;
  double step_adjust_c = 2.0;   // C, every coordinate (Corana / Goffe: 2)
  Eigen::VectorXd initial_step; // VM at the start; empty: UB - LB (Goffe: "not very important")
  SaStopRule stop_rule = SaStopRule::min_temperature;
  double min_temperature = 1e-6;  // T_min (Jagodnik 2010)
  double eps = 1e-6;            // EPS (Goffe)
  int neps = 4;                 // NEPS (Goffe)
  std::uint64_t seed = 1;
  SaRandomStream random_stream = SaRandomStream::counter;  // fingerprinted (if not mt19937_64)
  // Trial points evaluated at once by simulated_annealing_batch (k >= 1; > 1
  // needs the counter stream). Not fingerprinted: the result is the same for every k.
  int speculation = 1;
  // Which k trial points (see above). Not fingerprinted: the result is the same for both.
  SaSpeculationMode speculation_mode = SaSpeculationMode::tree;
  long max_evaluations = 0;     // 0: no limit. Not part of the fingerprint: a run stopped
                                // by it can be resumed with a larger limit.
  std::string problem_name;     // free text (one line) identifying the objective; fingerprinted
  CheckpointSettings checkpoint;
  ProgressCallback progress;    // once per temperature; e.g. print_progress_to_stderr
  // Polled before every evaluation; returning true writes a checkpoint (if a
  // path is set) and returns with StopReason::interrupted. An objective that
  // throws while it returns true also counts as interrupted (the state before
  // that evaluation is checkpointed).
  std::function<bool()> stop_requested;
};
// Throws std::invalid_argument naming the setting.
void validate(const SimulatedAnnealingSettings& settings, int dimension);

struct SimulatedAnnealingResult : OptimisationResult {
  Eigen::VectorXd step_lengths;  // VM at the end
  double temperature = 0.0;      // T at the end
  long accepted = 0;             // accepted trials (Goffe's NACC)
  long out_of_bounds = 0;        // trials redrawn inside the bounds (Goffe's NOBDS)
  long session_objective_calls = 0;  // points evaluated this session, discarded speculative trials included
  long session_rounds = 0;           // calls of the batch objective this session (f(x0) included)
};

// Minimise f over `bounds` from x0 (inside the bounds). The first
// evaluation is f(x0). With settings.checkpoint.path set, the state is written
// there and, if the file exists and `resume` is set, the run continues from
// it: the final result is then bit-identical to an uninterrupted run (for a
// deterministic f). Throws std::invalid_argument for bad input, CheckpointError
// for an unreadable or mismatched checkpoint; exceptions from f propagate
// (the last checkpoint written stays valid).
SimulatedAnnealingResult simulated_annealing(const Objective& f, const Bounds& bounds,
                                             const Eigen::VectorXd& x0,
                                             const SimulatedAnnealingSettings& settings);

// The same with the trials evaluated settings.speculation at a time by one
// call of f (which may evaluate them in parallel: make_parallel_batch_objective
// of cmaes.h, or over MPI ranks). Same result, bit for bit, for every
// speculation. An f that throws fails the run, also for a trial that the
// sequential algorithm would not have evaluated.
SimulatedAnnealingResult simulated_annealing_batch(const BatchObjective& f, const Bounds& bounds,
                                                   const Eigen::VectorXd& x0,
                                                   const SimulatedAnnealingSettings& settings);

// Number of temperatures the T < T_min rule runs, counting the first, by
// repeating T <- RT T exactly as the algorithm does.
long sa_temperature_count(double initial_temperature, double rt, double min_temperature);

}  // namespace fesarm
