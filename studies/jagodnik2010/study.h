#pragma once
#include "studies/shard_option.h"
// The Jagodnik 2010 study end to end (`fesarm jagodnik2010 CONFIG --out DIR`):
// optimise the PD gain structures on the 12 training tasks (eq. 4-6) with
// simulated annealing (Goffe 1994) or CMA-ES, checkpointed and resumable;
// evaluate each optimised controller on random tasks (generality,
// robustness, added friction, doubled mass: Table 4); record Fig. 4 and the
// Discussion's comparisons; write tables, figures and a report.
// Config schema: docs/jagodnik2010.md. A front end of the generic study: the
// config is translated (study_translation.h) and every movement, run and
// cost is computed by studies/study/ (docs/study.md).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config_reader.h"
#include "optimisation/cmaes.h"
#include "optimisation/simulated_annealing.h"
#include "studies/jagodnik2010/trial_evaluation.h"

namespace fesarm {

struct Jagodnik2010StudyConfig {
  std::vector<std::string> controllers{"2"};  // "24", "16", "2"
  std::string optimiser = "cmaes";             // "sa" or "cmaes"
  std::vector<std::uint64_t> seeds{1};
  double effort_weight_per_N = 0.05;           // W of eq. (4)
  int threads = 2;
  Eigen::Vector2d initial_kp_kd{1.0, 0.2};     // starting point, as the 2-parameter structure
  double gain_bound = 2.0;                     // gains in [-bound, bound]
  // Start each structure from the optimum of the richest smaller structure
  // already optimised in this study (2 -> 16 -> 24), as nested structures
  // allow; otherwise from initial_kp_kd.
  bool warm_start = false;
  double warm_start_sigma = 0.025;             // CMA-ES sigma0 of a warm-started run (fraction of range)
  SimulatedAnnealingSettings sa;
  int sa_speculation = 0;                      // sa.speculation: trial points at once; 0: ranks x threads / 12
  CmaesSettings cmaes;
  int evaluation_tasks = 1000;
  std::uint64_t evaluation_seed = 2010;
  std::uint64_t robustness_seed = 4;
  std::vector<std::string> tests{"generality", "robustness", "friction", "doubled_mass"};
  double friction_test_Nm = 1.0;
  FrictionLaw friction_test_law = FrictionLaw::tanh;  // evaluation.friction_model
  // Table 4 readings the paper leaves open (issue 30; docs/jagodnik2010.md).
  Table4Reading reading;
  bool robustness_draw_per_arm = false;        // one strength draw for all tasks, not one per trial
  double robustness_strength_min = 0.0, robustness_strength_max = 1.0;  // Fmax x U(min, max)
  bool robustness_start_at_stimulation = false;  // muscles in equilibrium at u(0) instead of relaxed
  double mass_test_scale = 2.0;
  bool p_only_comparison = true;               // Discussion: P-only vs PD
  bool pid_comparison = true;                  // Discussion: PID vs PD
  double pid_demo_ki = 2.0;                    // 1/(rad s): PD optimum plus this Ki; 0 = off
  double low_weight_per_N = 0.005;             // "too low W" run; 0 = off
  long extra_run_evaluations = 120;            // CMA-ES budget of the two extra runs
  bool make_figures = true;
  Jagodnik2010ArmOptions arm;
  TrialSettings trial;
};

Jagodnik2010StudyConfig read_jagodnik2010_study_config(const Config& config,
                                                       const MuscleRegistry& registry);

// Job arrays (docs/cluster.md): a shard runs only the optimisation runs
// (controller x seed, in config order) whose index i has i % count == index,
// and stops after them; a merge copies the finished checkpoints of shard
// folders into the output folder and runs the whole study, which takes
// every shard's result as stored (tables, gains, report as a single run).
struct StudyParts {
  ShardOption shard;                    // --shard I/N (studies/shard_option.h)
  std::vector<std::string> merge_dirs;  // --merge DIR...
};

// Returns the exit code: 0 done, 130 interrupted (checkpointed; re-run the
// same command to resume). Throws ConfigError / CheckpointError.
int run_jagodnik2010_study(const std::string& config_path, const std::string& out_dir,
                           const std::vector<std::string>& overrides, const std::string& command_line,
                           const StudyParts& parts = {});

}  // namespace fesarm
