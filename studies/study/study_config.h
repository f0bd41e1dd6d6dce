#pragma once
// The config of a scripted study, `fesarm study CONFIG --out DIR`
// (schema and every default: docs/study.md). Sections:
//   [arm] [muscle] [integrator] [task]   the arm as in `fesarm simulate` (arm.model =
//                                        jagodnik2010 | holzbaur2005), movement settings
//   [controllers.NAME]                   a gain-matrix layout with bounds and start values
//   [training]                           the task set the cost is optimised on
//   [cost]                               weights of the named terms (cost_terms.h)
//   [optimiser] [sa] [cmaes]             sa | cmaes | none, seeds, threads, settings
//   [test_tasks] [tests.NAME]            tests after the optimisation (perturbed arm, task set)
//   [readings] [report]                  SS/failure readings (Table4Reading), figures
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "arm_models/jagodnik2010_arm.h"
#include "engine/config_reader.h"
#include "optimisation/cmaes.h"
#include "optimisation/simulated_annealing.h"
#include "studies/jagodnik2010/trial_evaluation.h"
#include "studies/simulate_arms/holzbaur_simulate.h"
#include "studies/study/gain_layout.h"

namespace fesarm {

struct StudyTask {
  Eigen::VectorXd start_deg, target_deg;
};

// A test's changes to the arm (Table 4 of Jagodnik 2010 and more).
struct ArmPerturbation {
  double mass_scale = 1.0;                  // x the arm's masses and inertias
  double friction_Nm = -1.0;                // < 0: the arm's own (jagodnik2010 only)
  std::string friction_model;               // "": the arm's own; "tanh" | "stick_slip"
  double strength_scale = 1.0;              // x every muscle's Fmax
  bool random_strength = false;             // each muscle's Fmax x U(min, max)
  double strength_min = 0.0, strength_max = 1.0;
  std::uint64_t strength_seed = 4;
  bool strength_per_arm = false;            // one draw for every task, else one per task
  bool start_at_stimulation = false;        // muscles in equilibrium at the controller's u(0)
};

struct StudyTest {
  std::string name;
  std::vector<StudyTask> tasks;
  ArmPerturbation perturbation;
};

struct StudyController {
  std::string name;
  std::string layout_name;                  // the preset, or "explicit"
  GainLayout layout;
  Eigen::VectorXd lower, upper, start;      // per parameter
  Eigen::MatrixXd fixed_gains_start;        // start gain matrix (from [optimiser] start_from), or empty
  // The controller's own run (docs/study.md, "Runs"); empty / 0: the study's.
  std::string method;                       // "sa" | "cmaes" | "none"
  std::vector<std::uint64_t> seeds;
  long max_evaluations = 0;                 // of its method
  std::map<std::string, double> weights;    // its cost
  // Start from the best run of this earlier controller (its gains projected
  // onto this layout, clipped to the bounds); CMA-ES then starts with
  // sigma = warm_start_sigma (fraction of each range).
  std::string warm_start_from;
  double warm_start_sigma = 0.0;
  std::string problem_name;                 // "": the study's own description
};

// The arm: one of the arms of `fesarm simulate`.
struct StudyArm {
  std::string model;                        // "jagodnik2010" | "holzbaur2005"
  Jagodnik2010ArmOptions jagodnik;
  HolzbaurReachSetup holzbaur;              // holzbaur2005: its [arm] and [muscle] parts only
  std::shared_ptr<const HolzbaurArm> holzbaur_arm;  // loaded
  int dofs = 0, muscles = 0;
  std::vector<std::string> coordinate_names, muscle_names;
};

// A value to compare a result with (a paper's table): reference.CONTROLLER.TEST.QUANTITY.
struct StudyReference {
  std::string controller, test, quantity;   // test "training" or a test's name
  double value = 0.0;
};

struct StudyConfig {
  StudyArm arm;
  TrialSettings trial;
  std::vector<StudyController> controllers;
  std::vector<StudyTask> training;
  std::map<std::string, double> weights;    // cost term -> weight
  Table4Reading reading;
  std::string optimiser = "cmaes";          // "sa" | "cmaes" | "none"
  std::vector<std::uint64_t> seeds{1};
  int threads = 2;
  SimulatedAnnealingSettings sa;
  int sa_speculation = 0;                   // SA trials at once; 0: enough for every worker
  CmaesSettings cmaes;
  std::vector<StudyTest> tests;
  bool make_figures = true;
  std::vector<StudyReference> references;   // [reference]
  double reference_tolerance_percent = 0.0; // study.reference_tolerance_percent; 0: no met/missed
  toml::table effective;                    // every key with its value in force
};

// Reads and validates every key (ConfigError names file, key and value;
// unknown keys are errors). Loads the Holzbaur arm if asked for.
StudyConfig read_study_config(const Config& config, const MuscleRegistry& registry);

// Tasks for the arm's coordinates: n draws, start_j ~ U(start_lo_j, start_hi_j)
// then target_j ~ U(target_lo_j, target_hi_j) per task, from a portable
// generator (the Jagodnik random tasks for 2 joints in [20, 80] deg).
std::vector<StudyTask> draw_tasks(int n, std::uint64_t seed, const Eigen::VectorXd& start_lo,
                                  const Eigen::VectorXd& start_hi, const Eigen::VectorXd& target_lo,
                                  const Eigen::VectorXd& target_hi);

}  // namespace fesarm
