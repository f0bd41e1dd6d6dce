#pragma once
// One trial of Goffe's simulated annealing (simulated_annealing.h): the
// state of a run between two evaluations and the steps that move it, shared
// by the driver (simulated_annealing.cpp) and the speculation tree
// (sa_speculation.h). Internal to the optimiser.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "optimisation/random.h"
#include "optimisation/simulated_annealing.h"

namespace fesarm::sa_detail {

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

// Count one evaluation; a non-finite value becomes +inf (never accepted).
double count_evaluation(double v, SaState& st);
// Draw `which` (0: the step, 1: the redraw of an out-of-bounds trial, 2: the
// Metropolis uniform) of the trial about to be evaluated. The counter stream
// keys it by (seed, trial index = evaluations so far), so the draws of a
// trial do not depend on those before it; mt19937_64 draws in sequence.
double draw01(SaState& st, const SimulatedAnnealingSettings& s, std::uint32_t which);
// End of one temperature: Goffe's stop test, T <- RT T, restart from the best.
void end_temperature(SaState& st, const SimulatedAnnealingSettings& s);
// The trial point at the current position: x with coordinate h moved by
// U(-1, 1) VM_h, redrawn inside the bounds if outside.
Eigen::VectorXd propose(const Bounds& b, const SimulatedAnnealingSettings& s, SaState& st);
// The bookkeeping once the fate of the trial xp = propose(...) is known
// (accepted, with its counted value fp): best point, loop position, step
// lengths (Corana et al. 1987 eq. 2), end of temperature. Returns true if it
// completed a temperature. `known_f` false is the speculation tree's
// hypothetical acceptance: f' is not known yet, so the best point is left
// alone (the tree never uses a state that depends on it).
bool advance(bool accept, double fp, const Eigen::VectorXd& xp, const Bounds& b,
             const SimulatedAnnealingSettings& s, SaState& st, bool known_f = true);
// The bookkeeping after the trial xp = propose(...) was evaluated to fp:
// acceptance (Metropolis), then advance(). Returns true if it completed a
// temperature; *accepted tells whether xp was taken.
bool conclude(double fp, const Eigen::VectorXd& xp, const Bounds& b, const SimulatedAnnealingSettings& s,
              SaState& st, bool* accepted);

}  // namespace fesarm::sa_detail
