#include "optimisation/progress.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace fesarm {

std::string format_duration_s(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  char buf[64];
  if (s < 60.0) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else {
    const long total = static_cast<long>(std::llround(s));
    const long h = total / 3600, m = (total / 60) % 60, sec = total % 60;
    if (h > 0)
      std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", h, m, sec);
    else
      std::snprintf(buf, sizeof buf, "%ldm%02lds", m, sec);
  }
  return buf;
}

std::string format_progress(const OptimiserProgress& p) {
  const bool sa = p.algorithm == "simulated_annealing";
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%s] %s %ld  %s %.3e  best %.10g  evals %ld  %.3g/s  ETA %s",
                p.algorithm.c_str(), sa ? "temperature" : "generation", p.step,
                sa ? "T" : "sigma", p.temperature, p.best_f, p.evaluations,
                p.evaluations_per_s, format_duration_s(p.eta_s).c_str());
  return buf;
}

void print_progress_to_stderr(const OptimiserProgress& p) {
  std::cerr << format_progress(p) << '\n' << std::flush;
}

}  // namespace fesarm
