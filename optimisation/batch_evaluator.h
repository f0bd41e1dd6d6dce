#pragma once
// Many independent jobs evaluated at once, over the threads of this process
// or over the ranks of an MPI job (process_group.h) with threads inside each
// rank. The studies describe their work as jobs (vector of doubles in,
// vector of doubles out: a job's input must name everything it depends on)
// and never see MPI; the optimisers see a BatchObjective built on top.
//
// Determinism: job(input) must be a pure function of its input, the same
// function on every rank (the same binary, the same config). Then map()
// returns the same bits for any number of ranks and threads: nothing else
// depends on which rank or thread ran a job.
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "optimisation/job_order.h"

namespace fesarm {

using JobInput = std::vector<double>;
using JobOutput = std::vector<double>;
// Safe to call concurrently (threads inside a rank).
using Job = std::function<JobOutput(const JobInput&)>;
// Which jobs are alike in cost (job_order.h): jobs with equal keys take about
// the same time, e.g. one movement under nearby gains. With a key the
// evaluators start each map()'s jobs longest first, by the thread CPU time
// of the last job of the same key; without one, in index order. Either way
// out[i] = job(inputs[i]), the same bits: only the schedule changes.
using JobKey = std::function<std::size_t(const JobInput&)>;

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  // out[i] = job(inputs[i]) for every i, in order. If jobs throw, the error
  // of the lowest failing index is rethrown (a job that failed on another
  // rank as std::runtime_error with that rank's message); the others have
  // still run to the end.
  virtual std::vector<JobOutput> map(const std::vector<JobInput>& inputs) = 0;
  virtual int ranks() const = 0;
  virtual int threads_per_rank() const = 0;
  // Workers in all: ranks() * threads_per_rank().
  int workers() const { return ranks() * threads_per_rank(); }
};

// This process only: parallel_for (parallel.h) over `threads` threads.
std::unique_ptr<BatchEvaluator> make_thread_evaluator(Job job, int threads, JobKey key = {});

// Runs inputs[i] for i in [begin, end) on `threads` threads into out[i];
// returns the lowest failing index (end if none) and its exception in *error.
// The building block of both evaluators. order (optional): the indices in
// [begin, end) in the order to start them (a permutation; null: increasing);
// seconds (optional, size >= end): each job's thread CPU time into seconds[i].
// Every job runs whatever the order, so the failing set and the lowest
// failing index do not depend on it.
std::size_t run_jobs(const Job& job, const std::vector<JobInput>& inputs, std::size_t begin, std::size_t end,
                     int threads, std::vector<JobOutput>& out, std::exception_ptr* error,
                     const std::vector<std::size_t>* order = nullptr, std::vector<double>* seconds = nullptr);

// run_jobs over inputs[begin, end) started longest first by `schedule`
// under `key` (index order if key is empty), recording the new times.
std::size_t run_jobs_longest_first(const Job& job, const JobKey& key, LongestFirst& schedule,
                                   const std::vector<JobInput>& inputs, std::size_t begin, std::size_t end,
                                   int threads, std::vector<JobOutput>& out, std::exception_ptr* error);

}  // namespace fesarm
