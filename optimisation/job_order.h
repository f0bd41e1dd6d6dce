#pragma once
// Longest-first start order of a batch of jobs (issue 26). parallel_for
// hands indices to the first free thread; started in index order, a long
// job that comes last leaves the other threads idle at the end (the 12
// Jagodnik movements: a 2-thread makespan 6 % above perfect balance).
// Started longest first (Graham's LPT rule: R. L. Graham, "Bounds on
// multiprocessing timing anomalies", SIAM J. Appl. Math. 17 (1969), at most
// 4/3 of the optimal makespan) the tail is short.
//
// A job's time is not known before it runs, so the estimate is the time the
// last job of the same kind took (the caller says which jobs are alike: for
// a study, the same movement under other gains). Only which worker runs a
// job, and when, depends on the order; every job's result is the same bits
// (jobs are pure functions of their input, batch_evaluator.h).
#include <cstddef>
#include <unordered_map>
#include <vector>

namespace fesarm {

class LongestFirst {
 public:
  // The start order of jobs of kinds keys[0..n): kinds never timed first, in
  // index order, then by decreasing last measured time, ties in index order.
  // A permutation of 0..n-1; index order before any record().
  std::vector<std::size_t> order(const std::vector<std::size_t>& keys) const;
  // After a batch: job i (of kind keys[i]) took seconds[i]; for kinds that
  // occur several times, the last in index order is kept.
  void record(const std::vector<std::size_t>& keys, const std::vector<double>& seconds);

 private:
  std::unordered_map<std::size_t, double> seconds_;  // kind -> last measured time
};

// CPU time of the calling thread (s): a job's cost, undisturbed by other
// processes that hold the cores.
double thread_cpu_seconds();

}  // namespace fesarm
