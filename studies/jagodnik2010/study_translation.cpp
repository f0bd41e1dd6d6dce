#include "studies/jagodnik2010/study_translation.h"

#include <cstdio>

#include "studies/jagodnik2010/reach_config.h"
#include "studies/jagodnik2010/reaching_tasks.h"

namespace fesarm {

namespace {

std::vector<StudyTask> study_tasks(const std::vector<ReachingTask>& tasks) {
  std::vector<StudyTask> out;
  for (const ReachingTask& t : tasks) out.push_back({t.start_deg, t.target_deg});
  return out;
}

// The structures nest 2 -> 16 -> 24 (a warm start goes from left to right).
int richness(const std::string& structure) { return structure == "2" ? 0 : (structure == "16" ? 1 : 2); }

std::string problem_name(const std::string& structure, double w, double fl_width) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "jagodnik2010 structure %s W %.6f fl_width %.6f", structure.c_str(), w, fl_width);
  return buf;
}

}  // namespace

ArmPerturbation table4_perturbation(const Jagodnik2010StudyConfig& cfg, const std::string& test) {
  ArmPerturbation p;
  if (test == "friction") {
    p.friction_Nm = cfg.friction_test_Nm;
    p.friction_model = cfg.friction_test_law == FrictionLaw::stick_slip ? "stick_slip" : "tanh";
  }
  if (test == "doubled_mass") p.mass_scale = cfg.mass_test_scale;
  if (test == "robustness") {
    // Each muscle's Fmax scaled by U(min, max) (default U(0, 1), sec. 2.3.3),
    // per trial or once for all trials (evaluation.robustness_draw); the same
    // draws for every controller.
    p.random_strength = true;
    p.strength_min = cfg.robustness_strength_min;
    p.strength_max = cfg.robustness_strength_max;
    p.strength_seed = cfg.robustness_seed;
    p.strength_per_arm = cfg.robustness_draw_per_arm;
    p.start_at_stimulation = cfg.robustness_start_at_stimulation;
  }
  return p;
}

StudyConfig jagodnik2010_as_study(const Jagodnik2010StudyConfig& j, const MuscleRegistry& registry) {
  StudyConfig s;
  s.arm.model = "jagodnik2010";
  s.arm.jagodnik = j.arm;
  s.arm.dofs = 2;
  s.arm.coordinate_names = {"phi1", "phi2"};
  for (const auto& m : jagodnik2010_muscles()) s.arm.muscle_names.push_back(m.name);
  s.arm.muscles = static_cast<int>(s.arm.muscle_names.size());
  s.trial = j.trial;
  s.training = study_tasks(training_tasks());
  s.weights = {{"error_deg", 1.0}, {"effort_N", j.effort_weight_per_N}};
  s.reading = j.reading;
  s.optimiser = j.optimiser;
  s.seeds = j.seeds;
  s.threads = j.threads;
  s.sa = j.sa;
  s.sa_speculation = j.sa_speculation;
  s.cmaes = j.cmaes;
  s.make_figures = false;  // the study draws the paper's figures itself

  const double fl_width = registry.resolve_constants(j.arm.muscle_model, j.arm.muscle_constants).at("fl_width");
  const GainLayout shared2 = jagodnik_layout("2");
  const Eigen::MatrixXd start_gains = gains(shared2, j.initial_kp_kd);
  auto controller = [&](const std::string& name, const std::string& structure, double w) {
    StudyController k;
    k.name = name;
    k.layout_name = "jagodnik2010_" + structure;
    k.layout = jagodnik_layout(structure);
    const int n = k.layout.dimension();
    k.lower = Eigen::VectorXd::Constant(n, -j.gain_bound);
    k.upper = Eigen::VectorXd::Constant(n, j.gain_bound);
    k.start = parameters_from_gains(k.layout, start_gains).cwiseMax(k.lower).cwiseMin(k.upper);
    k.warm_start_sigma = j.warm_start_sigma;
    k.problem_name = problem_name(structure, w, fl_width);
    if (w != j.effort_weight_per_N) k.weights = {{"error_deg", 1.0}, {"effort_N", w}};
    return k;
  };
  for (const std::string& c : j.controllers) {
    StudyController k = controller(c, c, j.effort_weight_per_N);
    // Warm start: the richest smaller structure optimised before this one.
    if (j.warm_start)
      for (const StudyController& earlier : s.controllers)
        if (richness(earlier.name) < richness(c) &&
            (k.warm_start_from.empty() || richness(earlier.name) > richness(k.warm_start_from)))
          k.warm_start_from = earlier.name;
    s.controllers.push_back(k);
  }
  auto extra = [&](StudyController k) {
    k.method = "cmaes";
    k.seeds = {1};
    k.max_evaluations = j.extra_run_evaluations;
    s.controllers.push_back(k);
  };
  if (j.p_only_comparison) extra(controller("p_only", "p1", j.effort_weight_per_N));
  if (j.pid_comparison) {
    // Warm start: the best 2-parameter PD controller with Ki = 0.
    StudyController k = controller("pid", "pid", j.effort_weight_per_N);
    for (const std::string& c : j.controllers)
      if (c == "2") k.warm_start_from = "2";
    extra(k);
  }
  if (j.low_weight_per_N > 0.0) extra(controller("low_weight", "2", j.low_weight_per_N));

  const std::vector<StudyTask> evaluation = study_tasks(random_tasks(j.evaluation_tasks, j.evaluation_seed));
  for (const std::string& test : j.tests) s.tests.push_back({test, evaluation, table4_perturbation(j, test)});
  return s;
}

StudyConfig read_jagodnik2010_as_study(const Config& config, const MuscleRegistry& registry) {
  return jagodnik2010_as_study(read_jagodnik2010_study_config(config, registry), registry);
}

}  // namespace fesarm
