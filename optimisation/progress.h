#pragma once
// Progress reports of the long optimisation runs: called once per SA
// temperature and once per CMA-ES generation.
#include <functional>
#include <string>

namespace fesarm {

struct OptimiserProgress {
  std::string algorithm;          // "simulated_annealing" or "cmaes"
  long step = 0;                  // temperatures / generations completed
  double temperature = 0.0;       // SA: the temperature now in use; CMA-ES: step size sigma
  double best_f = 0.0;
  long evaluations = 0;           // whole run, across resumes
  double evaluations_per_s = 0.0; // this session
  // Estimated seconds to the end. SA with the T < T_min rule: exact count of
  // remaining evaluations (from T, RT, T_min; capped by max_evaluations) over
  // the session's rate. Otherwise from max_evaluations only; NaN if unknown.
  double eta_s = 0.0;
};

using ProgressCallback = std::function<void(const OptimiserProgress&)>;

// One line, e.g. "[simulated_annealing] T 12 = 1.41e+00  best 16.0817  evals 4800  1.2e+04/s  ETA 3m05s"
std::string format_progress(const OptimiserProgress& p);
// The default printer: format_progress(p) + '\n' to stderr.
void print_progress_to_stderr(const OptimiserProgress& p);

// "1h02m03s", "3m05s", "12.3s"; "?" for NaN / negative.
std::string format_duration_s(double seconds);

}  // namespace fesarm
