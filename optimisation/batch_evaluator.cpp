#include "optimisation/batch_evaluator.h"

#include <exception>
#include <mutex>

#include "optimisation/parallel.h"

namespace fesarm {

std::size_t run_jobs(const Job& job, const std::vector<JobInput>& inputs, std::size_t begin, std::size_t end,
                     int threads, std::vector<JobOutput>& out, std::exception_ptr* error,
                     const std::vector<std::size_t>* order, std::vector<double>* seconds) {
  std::mutex mutex;
  std::size_t failed = end;
  // Every job runs (no early stop), so the failing set does not depend on
  // the schedule; the lowest failing index is reported.
  parallel_for(end - begin, threads, [&](std::size_t k) {
    const std::size_t i = order ? (*order)[k] : begin + k;
    const double t0 = seconds ? thread_cpu_seconds() : 0.0;
    try {
      out[i] = job(inputs[i]);
      if (seconds) (*seconds)[i] = thread_cpu_seconds() - t0;
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (i < failed) {
        failed = i;
        *error = std::current_exception();
      }
    }
  });
  return failed;
}

std::size_t run_jobs_longest_first(const Job& job, const JobKey& key, LongestFirst& schedule,
                                   const std::vector<JobInput>& inputs, std::size_t begin, std::size_t end,
                                   int threads, std::vector<JobOutput>& out, std::exception_ptr* error) {
  if (!key) return run_jobs(job, inputs, begin, end, threads, out, error);
  std::vector<std::size_t> keys(end - begin);
  for (std::size_t i = begin; i < end; ++i) keys[i - begin] = key(inputs[i]);
  std::vector<std::size_t> order = schedule.order(keys);
  for (std::size_t& i : order) i += begin;
  std::vector<double> seconds(end, 0.0);
  const std::size_t failed = run_jobs(job, inputs, begin, end, threads, out, error, &order, &seconds);
  if (failed == end) schedule.record(keys, std::vector<double>(seconds.begin() + static_cast<std::ptrdiff_t>(begin), seconds.end()));
  return failed;
}

namespace {

class ThreadEvaluator final : public BatchEvaluator {
 public:
  ThreadEvaluator(Job job, int threads, JobKey key) : job_(std::move(job)), key_(std::move(key)), threads_(threads) {}
  std::vector<JobOutput> map(const std::vector<JobInput>& inputs) override {
    std::vector<JobOutput> out(inputs.size());
    std::exception_ptr error;
    if (run_jobs_longest_first(job_, key_, schedule_, inputs, 0, inputs.size(), threads_, out, &error) <
        inputs.size())
      std::rethrow_exception(error);
    return out;
  }
  int ranks() const override { return 1; }
  int threads_per_rank() const override { return threads_ <= 0 ? hardware_threads() : threads_; }

 private:
  Job job_;
  JobKey key_;
  LongestFirst schedule_;  // map() is called from one thread at a time
  int threads_;
};

}  // namespace

std::unique_ptr<BatchEvaluator> make_thread_evaluator(Job job, int threads, JobKey key) {
  return std::make_unique<ThreadEvaluator>(std::move(job), threads, std::move(key));
}

}  // namespace fesarm
