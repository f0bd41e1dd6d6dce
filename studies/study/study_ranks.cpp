#include "studies/study/study_ranks.h"

#include "studies/exit_codes.h"
#include "studies/jagodnik2010/trial_message.h"
#include "studies/stop_signal.h"
#include "studies/study/study_jobs.h"

namespace fesarm {

int serve_study_movements(ProcessGroup& group, const std::string& config_path,
                          const std::vector<std::string>& overrides, const StudyConfigReader& read) {
  install_stop_signal_handlers();
  const std::optional<std::string> text = group.broadcast(std::string());
  if (!text) return kExitBadInput;  // rank 0 failed before it started, and says why
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  const StudyConfig cfg = read(Config::from_string(*text, config_path, overrides), registry);
  const StudyJobs jobs(cfg, registry);
  group.serve(std::cref(jobs), cfg.threads, trial_request_kind);
  return kExitSuccess;
}

}  // namespace fesarm
