// The process group of an MPI job (Open MPI; any MPI-3 library): rank 0
// hands out blocks of jobs, computes its own block, and collects the others'
// replies. Only the calling thread of each rank talks to MPI
// (MPI_THREAD_FUNNELED); the threads run jobs. Waiting is by polling with
// short sleeps, not in a blocking receive: a busy-waiting rank would take a
// core from the threads doing the work (ranks x threads > cores is normal
// with --oversubscribe, and an idle worker rank costs nothing).
//
// Messages (all to or from rank 0, MPI_COMM_WORLD, errors returned, not fatal):
//   kTagWork   root -> rank:  doubles [count, first index, then per job: length, values...]
//   kTagResult rank -> root:  doubles [count, then per job: length, values...]
//   kTagError  rank -> root:  chars   "<index> <message>" of the lowest failing job
//   kTagText   root -> rank:  chars   (broadcast)
//   kTagStop   root -> rank:  nothing (released)
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "optimisation/process_group.h"
#include "optimisation/process_group_common.h"

namespace fesarm {

namespace {

constexpr int kTagWork = 1, kTagResult = 2, kTagError = 3, kTagText = 4, kTagStop = 5;
using Clock = std::chrono::steady_clock;

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

void pause_briefly() { std::this_thread::sleep_for(std::chrono::microseconds(50)); }

// Stops the whole job with a message (a rank is dead or hung).
[[noreturn]] void abort_job(const std::string& message) {
  std::fprintf(stderr, "fesarm: %s; stopping the MPI job. Re-run the same command (any number of ranks) to resume "
                       "from the last checkpoint.\n", message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

// Waits for a message from `source` with one of the tags (any if empty),
// polling; aborts the job after `timeout_s` (0: never).
MPI_Status wait_for(int source, double timeout_s, const char* waiting_for) {
  const auto t0 = Clock::now();
  while (true) {
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (flag) return status;
    if (timeout_s > 0.0 && std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s)
      abort_job("rank " + std::to_string(source) + " sent no " + waiting_for + " for " +
                std::to_string(static_cast<long>(timeout_s)) + " s (FESARM_MPI_TIMEOUT_S): it is dead or hung");
    pause_briefly();
  }
}

void complete(MPI_Request& request, double timeout_s, int rank) {
  const auto t0 = Clock::now();
  while (true) {
    int done = 0;
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    if (timeout_s > 0.0 && std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s)
      abort_job("rank " + std::to_string(rank) + " took no work for " + std::to_string(static_cast<long>(timeout_s)) +
                " s (FESARM_MPI_TIMEOUT_S): it is dead or hung");
    pause_briefly();
  }
}

std::vector<double> receive_doubles(const MPI_Status& status) {
  int count = 0;
  check(MPI_Get_count(&status, MPI_DOUBLE, &count), "MPI_Get_count");
  std::vector<double> data(static_cast<std::size_t>(count));
  check(MPI_Recv(data.data(), count, MPI_DOUBLE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return data;
}

std::string receive_chars(const MPI_Status& status) {
  int count = 0;
  check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
  std::string data(static_cast<std::size_t>(count), '\0');
  check(MPI_Recv(data.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return data;
}

// [count, then per vector: length, values...]
void pack(const std::vector<std::vector<double>>& v, std::size_t begin, std::size_t end, std::vector<double>& out) {
  out.push_back(static_cast<double>(end - begin));
  for (std::size_t i = begin; i < end; ++i) {
    out.push_back(static_cast<double>(v[i].size()));
    out.insert(out.end(), v[i].begin(), v[i].end());
  }
}

std::vector<std::vector<double>> unpack(const std::vector<double>& data, std::size_t offset) {
  auto bad = [] { throw std::runtime_error("MPI: malformed job message"); };
  if (data.size() <= offset) bad();
  const auto count = static_cast<std::size_t>(data[offset]);
  std::vector<std::vector<double>> v(count);
  std::size_t p = offset + 1;
  for (auto& x : v) {
    if (p >= data.size()) bad();
    const auto len = static_cast<std::size_t>(data[p++]);
    if (p + len > data.size()) bad();
    x.assign(data.begin() + static_cast<std::ptrdiff_t>(p), data.begin() + static_cast<std::ptrdiff_t>(p + len));
    p += len;
  }
  return v;
}

std::string error_text(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

class MpiGroup;

class MpiEvaluator final : public BatchEvaluator {
 public:
  MpiEvaluator(Job job, JobKey key, int threads, int size, double timeout_s)
      : job_(std::move(job)), key_(std::move(key)), threads_(threads), size_(size), timeout_s_(timeout_s) {}

  std::vector<JobOutput> map(const std::vector<JobInput>& inputs) override {
    const std::size_t count = inputs.size();
    std::vector<JobOutput> out(count);
    auto block_begin = [&](int r) { return count * static_cast<std::size_t>(r) / static_cast<std::size_t>(size_); };
    // Send every other rank its block, then compute block 0 here.
    std::vector<std::vector<double>> messages(static_cast<std::size_t>(size_));
    std::vector<MPI_Request> requests(static_cast<std::size_t>(size_), MPI_REQUEST_NULL);
    for (int r = 1; r < size_; ++r) {
      const std::size_t b = block_begin(r), e = block_begin(r + 1);
      if (b == e) continue;
      std::vector<double>& m = messages[static_cast<std::size_t>(r)];
      m.push_back(static_cast<double>(b));
      pack(inputs, b, e, m);
      check(MPI_Isend(m.data(), static_cast<int>(m.size()), MPI_DOUBLE, r, kTagWork, MPI_COMM_WORLD,
                      &requests[static_cast<std::size_t>(r)]),
            "MPI_Isend");
    }
    std::exception_ptr error;
    std::size_t failed = run_jobs_longest_first(job_, key_, schedule_, inputs, 0, block_begin(1), threads_, out, &error);
    if (failed == block_begin(1)) failed = count;  // none of block 0
    for (int r = 1; r < size_; ++r) {
      const std::size_t b = block_begin(r), e = block_begin(r + 1);
      if (b == e) continue;
      complete(requests[static_cast<std::size_t>(r)], timeout_s_, r);
      const MPI_Status status = wait_for(r, timeout_s_, "result");
      if (status.MPI_TAG == kTagResult) {
        auto results = unpack(receive_doubles(status), 0);
        if (results.size() != e - b) throw std::runtime_error("MPI: rank " + std::to_string(r) + " returned the wrong number of results");
        for (std::size_t i = b; i < e; ++i) out[i] = std::move(results[i - b]);
      } else if (status.MPI_TAG == kTagError) {
        const std::string text = receive_chars(status);
        const std::size_t space = text.find(' ');
        const std::size_t index = std::stoul(text.substr(0, space));
        if (index < failed) {
          failed = index;
          error = std::make_exception_ptr(std::runtime_error("rank " + std::to_string(r) + ": " + text.substr(space + 1)));
        }
      } else {
        throw std::runtime_error("MPI: unexpected message tag " + std::to_string(status.MPI_TAG) + " from rank " +
                                 std::to_string(r));
      }
    }
    if (failed < count) std::rethrow_exception(error);
    return out;
  }
  int ranks() const override { return size_; }
  int threads_per_rank() const override { return threads_; }

 private:
  Job job_;
  JobKey key_;
  LongestFirst schedule_;  // of this rank's block
  int threads_;
  int size_;
  double timeout_s_;
};

class MpiGroup final : public ProcessGroup {
 public:
  explicit MpiGroup(double timeout_s) : timeout_s_(timeout_s) {
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI: MPI_Init_thread failed");
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }
  ~MpiGroup() override {
    if (rank_ == 0) release();
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string description() const override { return "MPI, " + std::to_string(size_) + " ranks"; }

  std::optional<std::string> broadcast(const std::string& text) override {
    if (rank_ == 0) {
      for (int r = 1; r < size_; ++r)
        check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, r, kTagText, MPI_COMM_WORLD),
              "MPI_Send");
      return text;
    }
    const MPI_Status status = wait_for(0, 0.0, "text");
    if (status.MPI_TAG == kTagStop) {
      receive_chars(status);
      released_ = true;
      return std::nullopt;
    }
    return receive_chars(status);
  }

  std::unique_ptr<BatchEvaluator> evaluator(Job job, int threads, JobKey key = {}) override {
    if (rank_ != 0) throw std::logic_error("ProcessGroup::evaluator on a worker rank");
    return std::make_unique<MpiEvaluator>(std::move(job), std::move(key), threads, size_, timeout_s_);
  }

  void serve(const Job& job, int threads, const JobKey& key = {}) override {
    LongestFirst schedule;
    if (rank_ == 0) throw std::logic_error("ProcessGroup::serve on rank 0");
    while (!released_) {
      // The root may compute for hours between two batches: no timeout here
      // (a dead root is seen by mpirun, which stops the job).
      const MPI_Status status = wait_for(0, 0.0, "work");
      if (status.MPI_TAG == kTagStop) {
        receive_chars(status);
        released_ = true;
        return;
      }
      if (status.MPI_TAG != kTagWork) {
        receive_chars(status);  // a stray broadcast: ignore
        continue;
      }
      const std::vector<double> message = receive_doubles(status);
      const auto first = static_cast<std::size_t>(message.at(0));
      const std::vector<JobInput> inputs = unpack(message, 1);
      std::vector<JobOutput> out(inputs.size());
      std::exception_ptr error;
      const std::size_t failed = run_jobs_longest_first(job, key, schedule, inputs, 0, inputs.size(), threads, out, &error);
      if (failed < inputs.size()) {
        const std::string text = std::to_string(first + failed) + " " + error_text(error);
        check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagError, MPI_COMM_WORLD),
              "MPI_Send");
      } else {
        std::vector<double> reply;
        pack(out, 0, out.size(), reply);
        check(MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_DOUBLE, 0, kTagResult, MPI_COMM_WORLD),
              "MPI_Send");
      }
    }
  }

 private:
  // Root: tell every other rank to stop serving (also when the run failed).
  void release() {
    if (released_) return;
    released_ = true;
    for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD);
  }

  int rank_ = 0, size_ = 1;
  double timeout_s_;
  bool released_ = false;
};

}  // namespace

bool built_with_mpi() { return true; }

std::unique_ptr<ProcessGroup> start_process_group() {
  if (launcher_world_size() <= 1) return make_single_process_group();
  return std::make_unique<MpiGroup>(mpi_reply_timeout_s());
}

}  // namespace fesarm
