#include "optimisation/sa_step.h"

#include <cmath>
#include <limits>

#include "optimisation/counter_random.h"

namespace fesarm::sa_detail {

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
             const SimulatedAnnealingSettings& s, SaState& st, bool known_f) {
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

}  // namespace fesarm::sa_detail
