#include "optimisation/process_group_common.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "engine/bad_input.h"

namespace fesarm {

namespace {

class SingleProcess final : public ProcessGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string description() const override { return "one process"; }
  std::optional<std::string> broadcast(const std::string& text) override { return text; }
  std::unique_ptr<BatchEvaluator> evaluator(Job job, int threads, JobKey key = {}) override {
    return make_thread_evaluator(std::move(job), threads, std::move(key));
  }
  void serve(const Job&, int, const JobKey& = {}) override {}
};

int positive_env(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return (*end == '\0' && n > 0 && n < (1L << 30)) ? static_cast<int>(n) : 0;
}

}  // namespace

std::unique_ptr<ProcessGroup> make_single_process_group() { return std::make_unique<SingleProcess>(); }

int launcher_world_size() {
  // Open MPI's mpirun; MPICH/Hydra and Slurm's PMI-2; Slurm's srun (PMIx).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const int n = positive_env(name)) return n;
  if (std::getenv("PMIX_RANK"))
    if (const int n = positive_env("SLURM_NTASKS")) return n;
  return 1;
}

double mpi_reply_timeout_s() {
  const char* v = std::getenv("FESARM_MPI_TIMEOUT_S");
  if (!v || !*v) return 3600.0;
  char* end = nullptr;
  const double t = std::strtod(v, &end);
  if (*end != '\0' || !std::isfinite(t) || t < 0.0)
    throw BadInput(std::string("environment variable FESARM_MPI_TIMEOUT_S = '") + v +
                             "': expected seconds >= 0 (0 = no timeout)");
  return t;
}

}  // namespace fesarm
