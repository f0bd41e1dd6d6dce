#pragma once
// The trials a Freeman ILC checkpoint holds (0 if absent or half-written):
// what the kill-and-resume tests wait for.
#include <filesystem>
#include <string>

#include "engine/atomic_file.h"
#include "studies/freeman_ilc/ilc_run.h"

namespace fesarm::test {

inline int checkpointed_trials(const std::string& ck) {
  if (!std::filesystem::exists(ck)) return 0;
  try {
    return checkpoint_from_text(read_file(ck), ck).next_trial;
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace fesarm::test
