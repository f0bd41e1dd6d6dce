// Benchmark: one proposed-controller solve of the Liao study (eq. 12 on the
// splined null space, then the exact polish: what fesarm_liao times as
// "one proposed solve"), thread CPU time, with the Holzbaur evaluations it
// makes (the exact posture and stiffness parameters) timed on their own in
// the same run, so that the share of Ipopt's own work is seen.
// Usage: bench_liao_solve [rounds] [config] [mumps|dense]   (default 9, configs/liao_push.toml, both
// linear solvers side by side, alternating; the third argument: that one only, for a profile)
#include <algorithm>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_clock.h"
#include "engine/config_reader.h"
#include "optimisation/ipopt_clock.h"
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

struct Variant {
  const char* name;
  std::unique_ptr<fesarm::LiaoRunContext> rc;
  fesarm::LiaoControllerSettings pc;
  std::vector<double> t_solve, t_exact;
  fesarm::LiaoSolution s;
  fesarm::IpoptClock clock = fesarm::IpoptClock::coarse;
};

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 9;
  const std::string path = argc > 2 ? argv[2] : std::string(FESARM_SOURCE_DIR) + "/configs/liao_push.toml";
  // the two linear solvers side by side, alternating within each round
  std::vector<Variant> variants;
  const std::string only = argc > 3 ? argv[3] : "";  // one variant only (for a profile)
  struct Choice { const char* name; const char* solver; fesarm::IpoptClock clock; };
  for (const Choice& c : {Choice{"mumps, exact clock", "mumps", fesarm::IpoptClock::exact},
                          Choice{"dense, exact clock", "dense", fesarm::IpoptClock::exact},
                          Choice{"mumps, coarse clock", "mumps", fesarm::IpoptClock::coarse},
                          Choice{"dense, coarse clock", "dense", fesarm::IpoptClock::coarse}}) {
    if (!only.empty() && only != c.name) continue;
    Variant v;
    v.name = c.name;
    const fesarm::LiaoStudyConfig cfg = fesarm::read_liao_study_config(
        fesarm::Config::from_file(path, {std::string("ipopt.linear_solver=\"") + c.solver + "\""}));
    v.rc = fesarm::make_liao_run_context(cfg);
    v.pc = fesarm::liao_proposed_settings(cfg, fesarm::liao_min_potential_q2(v.rc->ctx));
    v.clock = c.clock;
    variants.push_back(std::move(v));
  }
  fesarm::HolzbaurData data = fesarm::make_holzbaur_data(*variants[0].rc->arm);
  for (int r = 0; r < rounds; ++r)
    for (Variant& v : variants) {
      const fesarm::ScopedIpoptClock clock(v.clock);  // every Ipopt solve of this variant
      const double c0 = fesarm::bench::thread_cpu_s();
      v.s = fesarm::solve_liao_proposed(v.rc->ctx, v.pc);
      const double c1 = fesarm::bench::thread_cpu_s();
      // the exact parameters at the solution's q2 (posture solve + lengths, R, dR/dq, f0m, J, dJ/dq, gravity)
      const fesarm::LiaoPostureParams p =
          fesarm::liao_exact_params(*v.rc->arm, data, v.rc->ctx.task, *v.rc->ctx.null_space, v.s.q2_rad);
      const double c2 = fesarm::bench::thread_cpu_s();
      v.t_solve.push_back(c1 - c0);
      v.t_exact.push_back(c2 - c1);
      if (!(p.V_J == p.V_J)) return 1;
    }
  std::printf("Liao proposed solve (%s), %d rounds, thread CPU, median (min, max):\n", path.c_str(), rounds);
  for (const Variant& v : variants) {
    const fesarm::LiaoSolution& s = v.s;
    std::printf("  %s (ran: linear solver %s, clock %s)\n", v.name, s.ipopt.linear_solver.c_str(),
                s.ipopt.clock.c_str());
    std::printf("    one proposed solve (spline solve + exact polish): %8.2f ms (%.2f, %.2f)  x%.2f vs %s\n",
                1e3 * median(v.t_solve), 1e3 * *std::min_element(v.t_solve.begin(), v.t_solve.end()),
                1e3 * *std::max_element(v.t_solve.begin(), v.t_solve.end()),
                median(variants[0].t_solve) / median(v.t_solve), variants[0].name);
    std::printf("    one set of exact parameters (posture solve + model): %8.3f ms\n", 1e3 * median(v.t_exact));
    std::printf("    result: ipopt=%s (polish: %d iterations; spline solve: %s) q2=%.6f deg cost=%.8f "
                "lambda_max=%.6f |eq4|=%.2e\n",
                s.ipopt.status_name.c_str(), s.ipopt.iterations, s.spline_status.c_str(), s.q2_rad * 180 / M_PI,
                s.cost, s.analysis.eigenvalues(0), s.force_residual_Nm);
  }
  return 0;
}
