// Benchmark: one proposed-controller solve of the Liao study (eq. 12 on the
// splined null space, then the exact polish: what fesarm_liao times as
// "one proposed solve"), thread CPU time, with the Holzbaur evaluations it
// makes (the exact posture and stiffness parameters) timed on their own in
// the same run, so that the share of Ipopt's own work is seen.
// Usage: bench_liao_solve [rounds] [config]   (default 9, configs/liao_push.toml)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_clock.h"
#include "engine/config_reader.h"
#include "studies/liao/liao_study.h"

#ifndef FESARM_SOURCE_DIR
#define FESARM_SOURCE_DIR "."
#endif

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 9;
  const std::string path = argc > 2 ? argv[2] : std::string(FESARM_SOURCE_DIR) + "/configs/liao_push.toml";
  const fesarm::LiaoStudyConfig cfg = fesarm::read_liao_study_config(fesarm::Config::from_file(path, {}));
  const auto rc = fesarm::make_liao_run_context(cfg);
  const double qg = fesarm::liao_min_potential_q2(rc->ctx);
  const fesarm::LiaoControllerSettings pc = fesarm::liao_proposed_settings(cfg, qg);
  fesarm::HolzbaurData data = fesarm::make_holzbaur_data(*rc->arm);
  std::vector<double> t_solve, t_exact;
  fesarm::LiaoSolution s;
  for (int r = 0; r < rounds; ++r) {
    const double c0 = fesarm::bench::thread_cpu_s();
    s = fesarm::solve_liao_proposed(rc->ctx, pc);
    const double c1 = fesarm::bench::thread_cpu_s();
    // the exact parameters at the solution's q2 (posture solve + lengths, R, dR/dq, f0m, J, dJ/dq, gravity)
    const fesarm::LiaoPostureParams p =
        fesarm::liao_exact_params(*rc->arm, data, rc->ctx.task, *rc->ctx.null_space, s.q2_rad);
    const double c2 = fesarm::bench::thread_cpu_s();
    t_solve.push_back(c1 - c0);
    t_exact.push_back(c2 - c1);
    if (!(p.V_J == p.V_J)) return 1;
  }
  std::printf("Liao proposed solve (%s), %d rounds, thread CPU, median:\n", path.c_str(), rounds);
  std::printf("  one proposed solve (spline solve + exact polish): %8.2f ms (min %.2f, max %.2f)\n",
              1e3 * median(t_solve), 1e3 * *std::min_element(t_solve.begin(), t_solve.end()),
              1e3 * *std::max_element(t_solve.begin(), t_solve.end()));
  std::printf("  one set of exact parameters (posture solve + model): %8.3f ms\n", 1e3 * median(t_exact));
  std::printf("  result: ipopt=%s (polish: %d iterations) q2=%.6f deg cost=%.8f lambda_max=%.6f |eq4|=%.2e\n",
              s.ipopt.status_name.c_str(), s.ipopt.iterations, s.q2_rad * 180 / M_PI, s.cost,
              s.analysis.eigenvalues(0), s.force_residual_Nm);
  return 0;
}
