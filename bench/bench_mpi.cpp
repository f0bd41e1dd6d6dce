// Benchmark (Release) of the MPI path (issue 27): what the model of
// bench/RESULTS.md "Scale-out" needs, measured, not assumed.
//   mpirun -np R build/bench/bench_mpi [evaluations=20] [threads=1]
// (also without mpirun: R = 1). Rank 0 prints one Markdown row per quantity:
//   - wall s per Jagodnik cost evaluation (12 training movements of 2 s at
//     the study's start gains) spread over R ranks x threads, and per CMA-ES
//     population (lambda = 6 for 2 parameters: 72 movements);
//   - communication: wall us per map() of 12 jobs that do nothing, with the
//     real message sizes (28 doubles in, 45 out per job): the per-evaluation
//     cost of going through the ranks;
//   - the serial part on rank 0 per evaluation: SA's own bookkeeping
//     (propose, speculate, conclude; 24 parameters, linear k = 1 and 8, tree
//     k = 8, 21 and 64) and the
//     decoding and pooling of 12 trial outcomes;
//   - per-movement thread CPU of the 12 training movements (mean, max), on rank 0.
#include "bench/bench_clock.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <utility>
#include <vector>

#include "optimisation/process_group.h"
#include "optimisation/simulated_annealing.h"
#include "studies/jagodnik2010/controller_structure.h"
#include "studies/jagodnik2010/reaching_tasks.h"
#include "studies/jagodnik2010/study_translation.h"
#include "studies/jagodnik2010/trial_message.h"
#include "studies/study/study_jobs.h"

using namespace fesarm;
using fesarm::bench::Clock;
using fesarm::bench::seconds_since;
using fesarm::bench::thread_cpu_s;

namespace {



constexpr double kEmptyJob = -1.0;  // a job input starting with this does nothing

}  // namespace

int main(int argc, char** argv) {
  const int evaluations = argc > 1 ? std::atoi(argv[1]) : 20;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const auto group = start_process_group();
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  Jagodnik2010StudyConfig cfg;
  cfg.tests.clear();
  const StudyConfig study = jagodnik2010_as_study(cfg, registry);
  const StudyJobs trials(study, registry);
  const Job job = [&trials](const JobInput& in) {
    if (in.at(0) == kEmptyJob) return JobOutput(45, 0.0);
    return trials(in);
  };
  if (!group->is_root()) {
    group->serve(job, threads);
    return 0;
  }
  const auto evaluator = group->evaluator(job, threads);
  const std::size_t tasks = training_tasks().size();
  const Eigen::MatrixXd G = gain_matrix(GainStructure::shared2, Eigen::Vector2d(1.0, 0.2));
  auto cost_inputs = [&](int points) {
    std::vector<JobInput> in;
    for (int p = 0; p < points; ++p)
      for (std::size_t i = 0; i < tasks; ++i) in.push_back(encode(TrialRequest{0, i, G}));
    return in;
  };
  auto pool_costs = [&](const std::vector<JobOutput>& out) {
    std::vector<TrialOutcome> t;
    for (const auto& o : out) t.push_back(decode_study_trial(o).outcome);
    return pooled_cost(t, 0.05).cost;
  };
  const char* where = group->size() > 1 ? "MPI" : "one process";
  std::printf("| quantity | ranks | threads per rank | value |\n|---|---|---|---|\n");

  // Cost evaluations, one at a time (SA with k = 1) and as a population.
  const auto one = cost_inputs(1);
  double cost = pool_costs(evaluator->map(one));  // warm-up
  auto t0 = Clock::now();
  for (int e = 0; e < evaluations; ++e) cost = pool_costs(evaluator->map(one));
  const double per_eval = seconds_since(t0) / evaluations;
  std::printf("| cost evaluation (12 movements), s [%s; cost %.4f] | %d | %d | %.4f (%.2f evaluations/s) |\n", where,
              cost, group->size(), threads, per_eval, 1.0 / per_eval);
  const auto population = cost_inputs(6);
  t0 = Clock::now();
  const int generations = std::max(1, evaluations / 6);
  for (int g = 0; g < generations; ++g) evaluator->map(population);
  const double per_generation = seconds_since(t0) / generations;
  std::printf("| CMA-ES population of 6 (72 movements), s | %d | %d | %.4f (%.2f evaluations/s) |\n", group->size(),
              threads, per_generation, 6.0 / per_generation);

  // Communication: 12 empty jobs with the real message sizes.
  std::vector<JobInput> empty = one;
  for (auto& in : empty) in[0] = kEmptyJob;
  // Wall time per map (minimum: the uncontended latency; median) and rank
  // 0's own CPU per map (packing, MPI calls, polling), which does not depend
  // on what else the machine runs.
  const int maps = 2000;
  std::vector<double> wall;
  const double cpu0 = thread_cpu_s();
  for (int m = 0; m < maps; ++m) {
    const auto m0 = Clock::now();
    evaluator->map(empty);
    wall.push_back(seconds_since(m0));
  }
  const double cpu_per_map = (thread_cpu_s() - cpu0) / maps;
  std::sort(wall.begin(), wall.end());
  std::printf("| map() of 12 empty jobs (28 doubles in, 45 out each): wall us min / median; rank 0 CPU us | %d | %d | %.1f / %.1f; %.1f |\n",
              group->size(), threads, 1e6 * wall.front(), 1e6 * wall[wall.size() / 2], 1e6 * cpu_per_map);

  // Rank 0's serial work per evaluation.
  {
    const auto out = evaluator->map(one);
    const int reps = 20000;
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r) cost = pool_costs(out);
    std::printf("| decode + pool 12 outcomes per evaluation, us | %d | %d | %.2f |\n", group->size(), threads,
                1e6 * seconds_since(t0) / reps);
    const int n = 24;
    const Bounds b{Eigen::VectorXd::Constant(n, -2.0), Eigen::VectorXd::Constant(n, 2.0)};
    const std::pair<SaSpeculationMode, int> rounds[] = {{SaSpeculationMode::linear, 1}, {SaSpeculationMode::linear, 8},
                                                        {SaSpeculationMode::tree, 8}, {SaSpeculationMode::tree, 21},
                                                        {SaSpeculationMode::tree, 64}};
    for (const auto& [mode, k] : rounds) {
      SimulatedAnnealingSettings s;
      s.speculation = k;
      s.speculation_mode = mode;
      s.max_evaluations = 200000;
      const auto batch = [](const std::vector<Eigen::VectorXd>& xs) {
        std::vector<double> f;
        for (const auto& x : xs) f.push_back(x.squaredNorm());
        return f;
      };
      const double cpu_start = thread_cpu_s();  // thread CPU: the machine may be shared
      const auto r = simulated_annealing_batch(batch, b, Eigen::VectorXd::Constant(n, 1.0), s);
      const double wall = thread_cpu_s() - cpu_start;
      std::printf("| SA bookkeeping (thread CPU), 24 parameters, %s k = %d: us per used evaluation; per evaluated point "
                  "(%ld evaluated, %ld used, %.2f per round) | %d | %d | %.2f; %.2f |\n",
                  to_string(mode).c_str(), k, r.session_objective_calls, r.evaluations,
                  static_cast<double>(r.evaluations) / static_cast<double>(r.session_rounds), group->size(), threads,
                  1e6 * wall / static_cast<double>(r.evaluations),
                  1e6 * wall / static_cast<double>(r.session_objective_calls));
    }
  }

  // Per-movement CPU (rank 0, one thread).
  {
    std::vector<double> cpu;
    for (std::size_t i = 0; i < tasks; ++i) {
      const double c0 = thread_cpu_s();
      trials(one[i]);
      cpu.push_back(thread_cpu_s() - c0);
    }
    double mean = 0.0;
    for (double c : cpu) mean += c / static_cast<double>(cpu.size());
    std::printf("| training movement thread CPU, ms: mean / max of 12 | %d | %d | %.2f / %.2f |\n", group->size(),
                threads, 1e3 * mean, 1e3 * *std::max_element(cpu.begin(), cpu.end()));
  }
  return 0;
}
