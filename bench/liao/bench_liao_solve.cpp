// Benchmark: one proposed-controller solve of the Liao study (eq. 12 on the
// splined null space + the exact polish), the current path against the one
// before issue 26 (central-difference stability Jacobian, no reuse of
// evaluations), interleaved in one run, thread CPU time.
// Usage: bench_liao_solve [rounds] [config]   (default 7, configs/liao_push.toml)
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
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::string path = argc > 2 ? argv[2] : std::string(FESARM_SOURCE_DIR) + "/configs/liao_push.toml";
  const fesarm::LiaoStudyConfig cfg = fesarm::read_liao_study_config(fesarm::Config::from_file(path, {}));
  const auto rc = fesarm::make_liao_run_context(cfg);
  const double qg = fesarm::liao_min_potential_q2(rc->ctx);
  fesarm::LiaoControllerSettings fast = fesarm::liao_proposed_settings(cfg, qg);
  fesarm::LiaoControllerSettings old = fast;
  old.before_issue26 = true;
  std::vector<double> t_old, t_new, ratio;
  fesarm::LiaoSolution s_old, s_new;
  for (int r = 0; r < rounds; ++r) {
    double c0 = fesarm::bench::thread_cpu_s();
    s_old = fesarm::solve_liao_proposed(rc->ctx, old);
    double c1 = fesarm::bench::thread_cpu_s();
    s_new = fesarm::solve_liao_proposed(rc->ctx, fast);
    double c2 = fesarm::bench::thread_cpu_s();
    t_old.push_back(c1 - c0);
    t_new.push_back(c2 - c1);
    ratio.push_back((c1 - c0) / (c2 - c1));
  }
  auto show = [](const char* name, const fesarm::LiaoSolution& s, double t) {
    std::printf("%-30s %8.2f ms  ipopt=%s iter=%d q2=%.6f deg cost=%.8f lambda_max=%.6f |eq4|=%.2e\n", name, 1e3 * t,
                s.ipopt.status_name.c_str(), s.ipopt.iterations, s.q2_rad * 180 / M_PI, s.cost,
                s.analysis.eigenvalues(0), s.force_residual_Nm);
  };
  std::printf("Liao proposed solve (%s, %d interleaved rounds, thread CPU, median):\n", path.c_str(), rounds);
  show("before issue 26", s_old, median(t_old));
  show("now", s_new, median(t_new));
  std::printf("ratio before/now: median %.2f (min %.2f, max %.2f)\n", median(ratio),
              *std::min_element(ratio.begin(), ratio.end()), *std::max_element(ratio.begin(), ratio.end()));
  std::printf("max |alpha_now - alpha_before| = %.3e\n", (s_new.alpha - s_old.alpha).cwiseAbs().maxCoeff());
  return 0;
}
