#pragma once
// The processes of one run. Started by an MPI launcher (mpirun, srun) in a
// build with FESARM_WITH_MPI, it is MPI_COMM_WORLD: rank 0 (the root) runs
// the study and alone reads and writes files; the other ranks serve jobs
// (batch_evaluator.h) until the root is done. Started any other way it is
// this process alone, and MPI is never initialised. The studies use only
// this interface; MPI itself lives in process_group_mpi.cpp.
//
// Failures never hang: a rank that dies is seen by mpirun, which stops the
// whole job with its own message; in addition the root gives up on a rank
// that has sent no reply for FESARM_MPI_TIMEOUT_S seconds (default 3600;
// 0 = wait forever), says so, and aborts the job (MPI_Abort). Checkpoints
// are written only by the root, atomically: re-running the command, with
// any number of ranks, resumes.
#include <memory>
#include <optional>
#include <string>

#include "optimisation/batch_evaluator.h"

namespace fesarm {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;  // the MPI group releases its workers and finalises MPI
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }
  // "MPI, 3 ranks" or "one process".
  virtual std::string description() const = 0;

  // Root: text (a config file) to every rank; the others receive it here.
  // Returns the root's text on every rank; on the others nullopt if the root
  // released them instead (it failed before sending, and reports why).
  virtual std::optional<std::string> broadcast(const std::string& text_on_root) = 0;

  // Root: an evaluator that spreads a map() over every rank, `threads` in
  // each (the others must be in serve() with the same job). At most one at
  // a time. key: see batch_evaluator.h (longest first within each rank).
  virtual std::unique_ptr<BatchEvaluator> evaluator(Job job, int threads, JobKey key = {}) = 0;

  // Other ranks: run the root's jobs until it releases them (end of the
  // run, or the root's error: the root reports it). Returns when released.
  virtual void serve(const Job& job, int threads, const JobKey& key = {}) = 0;
};

// The group this process belongs to (see above). Throws BadInput (exit 2)
// if started by an MPI launcher with more than one rank in a build without
// MPI (each process would run the whole study into the same folder), or if
// FESARM_MPI_TIMEOUT_S is malformed.
std::unique_ptr<ProcessGroup> start_process_group();

// True in a build with FESARM_WITH_MPI.
bool built_with_mpi();

// Size of the job as the launcher announces it in the environment
// (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX size via SLURM_NTASKS); 1 if none.
int launcher_world_size();

}  // namespace fesarm
