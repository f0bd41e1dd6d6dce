// Benchmark (Release): evaluations per second of the Jagodnik 2010 cost
// f(G) = f_error + W f_effort over the 12 training tasks (what every SA or
// CMA-ES step costs), on 1 and 2 threads, and how much of a movement is the
// per-trial model build, and the two dense linear solvers of the Newton
// iterations side by side (SUNDIALS' SUNLinSol_Dense and fesarm's
// engine/dense_lu_solver.h; alternating runs on one thread, timed in thread
// CPU so that other jobs on the machine distort less; the costs must agree
// to the last bit). Gains: 2-parameter structure, the study's initial
// point (Kp 1, Kd 0.2) and the first CMA-ES optimum (Kp 0.956134, Kd 0.136090,
// studies/results/jagodnik2010/cmaes_simbody_engine/gains.csv; kept fixed so
// that figures stay comparable across engine versions). Prints Markdown for
// bench/RESULTS.md.
//   build/bench/bench_jagodnik_cost [repetitions=5]
//   build/bench/bench_jagodnik_cost --issue26 [rounds=15]
//     only the issue-26 comparison (reference movement against the 12-task
//     evaluation), with each task's thread CPU and the 2-thread makespan of
//     parallel_for's schedule on those CPU times.
//   build/bench/bench_jagodnik_cost --profile [evaluations=300]
//     the 12-task evaluation of the optimisers' path (studies/study) repeated
//     on one thread (for perf).
#include "bench/bench_clock.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <ctime>
#include <vector>

#include "arm_models/jagodnik2010_arm.h"
#include "bench/closed_form_arm.h"
#include "engine/arm_system.h"
#include "engine/pd_controller.h"
#include "engine/model.h"
#include "muscles/muscle_registry.h"
#include "studies/jagodnik2010/controller_structure.h"
#include "studies/jagodnik2010/reaching_tasks.h"
#include "optimisation/batch_evaluator.h"
#include "studies/jagodnik2010/study_translation.h"
#include "studies/jagodnik2010/trial_evaluation.h"
#include "studies/jagodnik2010/trial_message.h"
#include "studies/study/study_jobs.h"

using namespace fesarm;
using fesarm::bench::Clock;
using fesarm::bench::seconds_since;
using fesarm::bench::thread_cpu_s;

namespace {



double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Eigen::MatrixXd two_parameter_gains(double kp, double kd) {
  return gain_matrix(GainStructure::shared2, Eigen::Vector2d(kp, kd));
}


// Issue 26: the reference movement (README example, (20, 20) -> (80, 80) deg,
// Kp 1, Kd 0.2, rtol 1e-6) with the hand-written closed-form right-hand
// side under CVODE with its difference-quotient Jacobian, against the
// default engine's 12-task cost on 2 threads; thread CPU for the movement,
// process CPU (both threads) for the evaluations, interleaved. Three
// evaluations side by side: run_trials (one model build per evaluation,
// tasks in index order: the first two rounds' measure), and the path the
// optimisers take (studies/study: StudyJobs with the model built once per
// arm, movements as jobs of the thread evaluator) in index order and
// longest first (job_order.h). per_task: also each task's thread CPU on one
// thread (interleaved too), the one-thread evaluations, and the 2-thread
// makespans of both schedules on those times.
void issue26_ratio(const MuscleRegistry& registry, const Jagodnik2010ArmOptions& arm,
                   const TrialSettings& settings, const std::vector<ReachingTask>& tasks, int rounds,
                   bool per_task) {
    const Eigen::Vector2d target(80 * M_PI / 180, 80 * M_PI / 180);
    ClosedFormArm closed(example_gains(), target);
    auto model = build_model(make_jagodnik2010_arm(arm, registry));
    PDController pd(example_gains(), target);
    ArmSystem engine(*model, pd);
    InitialCondition ic;
    ic.q_rad = Eigen::Vector2d(20 * M_PI / 180, 20 * M_PI / 180);
    const std::vector<double> y0 = initial_state(engine, ic, pd);
    IntegratorSettings reference;  // stock CVODE: its own DQ Jacobian, dense solver and serial vectors
    reference.jacobian = "difference_quotient";
    reference.linear_solver = "sundials_dense";
    reference.fixed_size_vectors = false;
    const Eigen::MatrixXd G = two_parameter_gains(0.956134, 0.136090);
    // The study path: what `fesarm jagodnik2010` and `fesarm study` evaluate.
    const StudyConfig study_cfg = jagodnik2010_as_study(Jagodnik2010StudyConfig{}, registry);
    const StudyJobs jobs(study_cfg, registry);
    const auto in_order = make_thread_evaluator(std::cref(jobs), 2);
    const auto longest_first = make_thread_evaluator(std::cref(jobs), 2, trial_request_kind);
    const auto one_thread = make_thread_evaluator(std::cref(jobs), 1);
    std::vector<double> ref_ms, trials_cpu_ms, order_cpu_ms, lpt_cpu_ms, eval1_ms, study1_ms;
    std::vector<std::vector<double>> task_ms(tasks.size());
    std::vector<double> y(y0.size());
    constexpr double kRadPerDeg = M_PI / 180;
    std::vector<std::vector<double>> first_outcomes;  // every evaluation must give these bits
    auto same_bits = [&](const std::vector<TrialOutcome>& outcomes) {
      std::vector<std::vector<double>> e;
      for (const TrialOutcome& o : outcomes) e.push_back(encode(o));
      if (first_outcomes.empty()) first_outcomes = e;
      if (e != first_outcomes) {
        std::fprintf(stderr, "an evaluation gave other bits than the first\n");
        std::exit(1);
      }
    };
    auto outcomes = [](const std::vector<StudyTrial>& trials) {
      std::vector<TrialOutcome> o;
      for (const StudyTrial& t : trials) o.push_back(t.outcome);
      return o;
    };
    auto process_cpu_ms = [](auto&& f) {
      const double p0 = process_cpu_s();
      f();
      return 1e3 * (process_cpu_s() - p0);
    };
    for (int r = 0; r < rounds; ++r) {
      if (per_task) {
        double c1 = thread_cpu_s();
        same_bits(run_trials(registry, {arm}, G, tasks, settings, 1));
        eval1_ms.push_back(1e3 * (thread_cpu_s() - c1));
        c1 = thread_cpu_s();
        same_bits(outcomes(run_study_jobs(*one_thread, jobs, 0, {G})[0]));
        study1_ms.push_back(1e3 * (thread_cpu_s() - c1));
        for (std::size_t i = 0; i < tasks.size(); ++i) {
          const double c2 = thread_cpu_s();
          run_movement(*model, G, tasks[i].start_deg * kRadPerDeg, tasks[i].target_deg * kRadPerDeg, settings);
          task_ms[i].push_back(1e3 * (thread_cpu_s() - c2));
        }
      }
      const double c0 = thread_cpu_s();
      auto integ = make_integrator(reference, closed);
      integ->initialize(0.0, y0.data());
      for (int k = 1; k <= 2000; ++k) integ->advance(0.001 * k, y.data());
      ref_ms.push_back(1e3 * (thread_cpu_s() - c0));
      std::vector<TrialOutcome> a, b, c;
      trials_cpu_ms.push_back(process_cpu_ms([&] { a = run_trials(registry, {arm}, G, tasks, settings, 2); }));
      order_cpu_ms.push_back(process_cpu_ms([&] { b = outcomes(run_study_jobs(*in_order, jobs, 0, {G})[0]); }));
      lpt_cpu_ms.push_back(process_cpu_ms([&] { c = outcomes(run_study_jobs(*longest_first, jobs, 0, {G})[0]); }));
      same_bits(a);
      same_bits(b);
      same_bits(c);
    }
    const double ref = median(ref_ms);
    const double trials_cpu = median(trials_cpu_ms) / 2, order_cpu = median(order_cpu_ms) / 2,
                 lpt_cpu = median(lpt_cpu_ms) / 2;
    std::printf("\n| quantity (median of %d interleaved rounds; all 12-task evaluations the same bits) | ms | "
                "ratio to the reference movement |\n|---|---|---|\n", rounds);
    std::printf("| reference movement: closed form, CVODE difference-quotient Jacobian (thread CPU) | %.3f | 1 |\n", ref);
    std::printf("| 12-task evaluation, run_trials (model built per evaluation, index order), 2 threads, process CPU / 2 "
                "| %.2f | %.3f |\n", trials_cpu, trials_cpu / ref);
    std::printf("| 12-task evaluation, study path (model built once), index order, 2 threads, process CPU / 2 "
                "| %.2f | %.3f |\n", order_cpu, order_cpu / ref);
    std::printf("| 12-task evaluation, study path, longest first, 2 threads, process CPU / 2 | %.2f | %.3f |\n",
                lpt_cpu, lpt_cpu / ref);
    const double evals = 352801.0;  // faithful 24-parameter SA: 147 temperatures x 2400, + 1
    std::printf("projected faithful 24-parameter SA (%.0f evaluations, 2 threads, study path longest first): "
                "%.1f min at CPU / 2\n", evals, evals * lpt_cpu / 6e4);
    if (!per_task) return;
    std::vector<double> med(tasks.size());
    double sum = 0.0;
    std::printf("\n| task | start -> target (deg) | thread CPU ms (median) | ratio to the reference |\n|---|---|---|---|\n");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      med[i] = median(task_ms[i]);
      sum += med[i];
      std::printf("| %zu | (%.0f, %.0f) -> (%.0f, %.0f) | %.3f | %.3f |\n", i, tasks[i].start_deg[0],
                  tasks[i].start_deg[1], tasks[i].target_deg[0], tasks[i].target_deg[1], med[i], med[i] / ref);
    }
    // parallel_for hands out the next index of the order to the first free thread.
    auto makespan = [&](const std::vector<std::size_t>& order) {
      double busy[2] = {0.0, 0.0};
      for (std::size_t i : order) *std::min_element(busy, busy + 2) += med[i];
      return std::max(busy[0], busy[1]);
    };
    std::vector<std::size_t> index_order(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) index_order[i] = i;
    std::vector<std::size_t> lpt = index_order;
    std::stable_sort(lpt.begin(), lpt.end(), [&](std::size_t x, std::size_t z) { return med[x] > med[z]; });
    const double m_index = makespan(index_order), m_lpt = makespan(lpt);
    std::printf("sum of the 12 movements %.2f ms (%.3f x reference each on average); one-thread evaluation "
                "thread CPU: run_trials %.2f ms (%.2f ms above the sum), study path %.2f ms (%.2f ms above the sum)\n",
                sum, sum / tasks.size() / ref, median(eval1_ms), median(eval1_ms) - sum, median(study1_ms),
                median(study1_ms) - sum);
    std::printf("2-thread makespan on these times: index order %.2f ms = %.3f x reference, longest first %.2f ms = "
                "%.3f x, perfect balance %.2f ms = %.3f x\n",
                m_index, m_index / ref, m_lpt, m_lpt / ref, sum / 2, sum / 2 / ref);
    // The study path's cost above the movements (the per-job observer,
    // request decoding, the root's encoding): as if all serial (added to the
    // makespan: an upper bound) and as if all per job (each movement scaled
    // by one-thread study evaluation / sum of the movements).
    const double overhead = std::max(0.0, median(study1_ms) - sum), scale = median(study1_ms) / sum;
    std::printf("estimated 2-thread wall time on two free cores (study path, longest first): makespan x %.4f "
                "(overhead per job) = %.2f ms = %.3f x reference, faithful SA %.1f min; makespan + overhead (all "
                "serial, upper bound) = %.2f ms = %.3f x, SA %.1f min\n",
                scale, m_lpt * scale, m_lpt * scale / ref, evals * m_lpt * scale / 6e4, m_lpt + overhead,
                (m_lpt + overhead) / ref, evals * (m_lpt + overhead) / 6e4);
  }
}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  const Jagodnik2010ArmOptions arm;
  TrialSettings settings;  // T = 2 s, CVODE rtol 1e-6 (the study's defaults)
  const auto tasks = training_tasks();
  if (mode == "--issue26") {
    issue26_ratio(registry, arm, settings, tasks, argc > 2 ? std::max(3, std::atoi(argv[2])) : 15, true);
    return 0;
  }
  if (mode == "--profile") {
    const Eigen::MatrixXd G = two_parameter_gains(0.956134, 0.136090);
    const int n = argc > 2 ? std::max(1, std::atoi(argv[2])) : 300;
    // The optimisers' path (studies/study), one thread.
    const StudyConfig study_cfg = jagodnik2010_as_study(Jagodnik2010StudyConfig{}, registry);
    const StudyJobs jobs(study_cfg, registry);
    const auto evaluator = make_thread_evaluator(std::cref(jobs), 1);
    double cost = 0.0;
    for (int i = 0; i < n; ++i) {
      std::vector<TrialOutcome> trials;
      const auto out = run_study_jobs(*evaluator, jobs, 0, {G});
      for (const StudyTrial& t : out[0]) trials.push_back(t.outcome);
      cost += pooled_cost(trials, 0.05).cost;
    }
    std::printf("mean cost %.17g\n", cost / n);
    return 0;
  }
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;

  // Model build alone (run_trial builds one per movement).
  const int builds = 200;
  const auto tb = Clock::now();
  for (int i = 0; i < builds; ++i) build_model(make_jagodnik2010_arm(arm, registry));
  const double build_ms = 1e3 * seconds_since(tb) / builds;
  const auto tb2 = Clock::now();
  for (int i = 0; i < builds; ++i) {
    ModelSpec spec = make_jagodnik2010_arm(arm, registry);
    spec.allow_pin_tree_dynamics = false;  // no pin-tree extraction and check
    build_model(std::move(spec));
  }
  const double build_simbody_ms = 1e3 * seconds_since(tb2) / builds;

  std::printf("| gains (Kp, Kd) | threads | s per evaluation (12 movements) | evaluations/s | ms per movement |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const auto& [kp, kd] : {std::pair{1.0, 0.2}, std::pair{0.956134, 0.136090}}) {
    const Eigen::MatrixXd G = two_parameter_gains(kp, kd);
    double cost1 = 0.0;
    for (int threads : {1, 2}) {
      std::vector<double> t;
      double cost = 0.0;
      for (int r = 0; r < reps; ++r) {
        const auto t0 = Clock::now();
        const auto trials = run_trials(registry, {arm}, G, tasks, settings, threads);
        t.push_back(seconds_since(t0));
        cost = pooled_cost(trials, 0.05).cost;
      }
      if (threads == 1) cost1 = cost;
      if (cost != cost1) {
        std::fprintf(stderr, "cost differs between 1 and 2 threads: %.17g vs %.17g\n", cost1, cost);
        return 1;
      }
      const double med = median(t);
      std::printf("| (%.3f, %.3f), cost %.4f | %d | %.3f | %.2f | %.1f |\n", kp, kd, cost, threads, med, 1.0 / med,
                  1e3 * med * threads / tasks.size());
    }
  }
  // The linear solver of the Newton iterations, side by side.
  {
    const Eigen::MatrixXd G = two_parameter_gains(0.956134, 0.136090);
    const char* solvers[2] = {"sundials_dense", "dense_lu"};
    std::vector<double> cpu[2];
    double cost[2] = {0.0, 0.0};
    for (int r = 0; r < reps; ++r)
      for (int k = 0; k < 2; ++k) {
        TrialSettings s = settings;
        s.simulation.integrator.linear_solver = solvers[k];
        const double c0 = thread_cpu_s();
        const auto trials = run_trials(registry, {arm}, G, tasks, s, 1);
        cpu[k].push_back(thread_cpu_s() - c0);
        cost[k] = pooled_cost(trials, 0.05).cost;
      }
    if (cost[0] != cost[1]) {
      std::fprintf(stderr, "cost differs between the linear solvers: %.17g vs %.17g\n", cost[0], cost[1]);
      return 1;
    }
    std::printf("\n| linear solver, gains (0.956, 0.136), 1 thread | CPU s per evaluation (median of %d) | "
                "ratio to sundials_dense |\n|---|---|---|\n", reps);
    for (int k = 0; k < 2; ++k)
      std::printf("| %s | %.4f | %.3f |\n", solvers[k], median(cpu[k]), median(cpu[k]) / median(cpu[0]));
    std::printf("(cost %.17g with both)\n", cost[0]);
  }
  issue26_ratio(registry, arm, settings, tasks, 3 * reps, false);
  // Jacobian of the Newton iterations: CVODE's difference quotients (one RHS
  // per state, the engine before issue 26) against the arm's structured one
  // at several Jacobian ages; 1 thread, thread CPU, alternating.
  {
    const Eigen::MatrixXd G = two_parameter_gains(0.956134, 0.136090);
    struct Variant { const char* name; const char* jacobian; long msbj, msbp; bool stock; };
    const Variant variants[] = {
        {"stock SUNDIALS: CVODE difference quotients, SUNLinSol_Dense, serial vectors", "difference_quotient", 0, 0, true},
        {"CVODE difference quotients, fesarm dense LU + fixed-size vectors", "difference_quotient", 0, 0, false},
        {"structured, msbj 51, msbp 20 (CVODE's policy)", "problem", 51, 20, false},
        {"structured, msbj 10, msbp 20", "problem", 10, 20, false},
        {"structured, msbj 5, msbp 20", "problem", 5, 20, false},
        {"structured, msbj 5, msbp 10", "problem", 5, 10, false},
        {"structured, msbj 8, msbp 10 (default)", "problem", 0, 0, false}};
    const int nv = sizeof variants / sizeof variants[0];
    std::vector<std::vector<double>> cpu(nv);
    std::vector<double> cost(nv);
    for (int r = 0; r < reps; ++r)
      for (int k = 0; k < nv; ++k) {
        TrialSettings s = settings;
        s.simulation.integrator.jacobian = variants[k].jacobian;
        s.simulation.integrator.max_steps_between_jacobians = variants[k].msbj;
        s.simulation.integrator.linear_setup_frequency = variants[k].msbp;
        if (variants[k].stock) {
          s.simulation.integrator.linear_solver = "sundials_dense";
          s.simulation.integrator.fixed_size_vectors = false;
        }
        const double c0 = thread_cpu_s();
        const auto trials = run_trials(registry, {arm}, G, tasks, s, 1);
        cpu[k].push_back(thread_cpu_s() - c0);
        cost[k] = pooled_cost(trials, 0.05).cost;
      }
    std::printf("\n| Jacobian, gains (0.956, 0.136), 1 thread | CPU s per evaluation (median of %d) | ratio | cost |\n"
                "|---|---|---|---|\n", reps);
    for (int k = 0; k < nv; ++k)
      std::printf("| %s | %.4f | %.3f | %.9f |\n", variants[k].name, median(cpu[k]), median(cpu[k]) / median(cpu[0]),
                  cost[k]);
  }
  std::printf("\nbuild_model() of the arm: %.2f ms (once per movement), of which the pin-tree extraction and "
              "its check against Simbody %.2f ms; mean of %d builds\n",
              build_ms, build_ms - build_simbody_ms, builds);
  return 0;
}
