#pragma once
// A scripted study over the ranks of an MPI job (process_group.h): rank 0
// runs the study and alone reads and writes files; every other rank gets the
// config text rank 0 read, builds the same StudyConfig from it and serves the
// study's movements (study_jobs.h) until rank 0 is done. Started any other
// way, the process is rank 0 of a group of one.
#include <functional>
#include <string>
#include <vector>

#include "optimisation/process_group.h"
#include "studies/study/study_config.h"

namespace fesarm {

using StudyConfigReader = std::function<StudyConfig(const Config&, const MuscleRegistry&)>;

// A rank other than 0. SIGINT/SIGTERM (mpirun forwards them to every rank)
// are left to rank 0, which checkpoints and releases the workers. Returns
// the exit code (kExitBadInput if rank 0 failed before it started).
int serve_study_movements(ProcessGroup& group, const std::string& config_path,
                          const std::vector<std::string>& overrides, const StudyConfigReader& read);

}  // namespace fesarm
