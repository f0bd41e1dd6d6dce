#include "studies/study/study_trials.h"

#include "engine/atomic_file.h"
#include "engine/trajectory.h"
#include "optimisation/random.h"

namespace fesarm {

namespace {
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
}

PreparedArm prepare_arm(const StudyArm& arm, const ArmPerturbation& p, std::size_t n) {
  PreparedArm out;
  if (arm.model == "holzbaur2005") {
    if (p.mass_scale == 1.0 && p.strength_scale == 1.0) {
      out.holzbaur = arm.holzbaur_arm;
    } else {
      HolzbaurArmOptions o = arm.holzbaur.arm;
      o.body_mass_kg *= p.mass_scale;  // Winter's segment masses scale with it
      o.fes_force_scale *= p.strength_scale;
      out.holzbaur = HolzbaurArm::load(o);
    }
    return out;
  }
  // As the Jagodnik study's tests (Table 4): friction, mass, strengths.
  Jagodnik2010ArmOptions a = arm.jagodnik;
  if (p.friction_Nm >= 0.0) a.friction_Nm = p.friction_Nm;
  if (!p.friction_model.empty()) a.friction_law = p.friction_model == "stick_slip" ? FrictionLaw::stick_slip : FrictionLaw::tanh;
  if (p.mass_scale != 1.0) a.mass_scale = arm.jagodnik.mass_scale * p.mass_scale;
  if (p.strength_scale != 1.0)
    for (double& s : a.strength_scale) s *= p.strength_scale;
  if (!p.random_strength) {
    out.jagodnik = {a};
    return out;
  }
  // Each muscle's Fmax x U(min, max) (Jagodnik sec. 2.3.3), per trial or once for all.
  const double lo = p.strength_min, width = p.strength_max - lo;
  Rng rng(p.strength_seed);
  for (double& s : a.strength_scale) s = lo + width * uniform01(rng);
  out.jagodnik.assign(n == 0 ? 1 : n, a);
  for (std::size_t i = 1; !p.strength_per_arm && i < n; ++i)
    for (double& s : out.jagodnik[i].strength_scale) s = lo + width * uniform01(rng);
  return out;
}

TrialSettings trial_settings_for(const TrialSettings& base, const ArmPerturbation& p) {
  TrialSettings t = base;
  t.start_at_initial_stimulation = p.start_at_stimulation;
  return t;
}

namespace {

std::shared_ptr<const Model> build_arm(const StudyArm& arm, const PreparedArm& prepared, std::size_t i,
                                       const MuscleRegistry& registry) {
  if (arm.model == "jagodnik2010")
    return build_model(make_jagodnik2010_arm(prepared.jagodnik.size() == 1 ? prepared.jagodnik[0] : prepared.jagodnik[i],
                                             registry));
  return build_model(make_holzbaur2005_spec(prepared.holzbaur, registry, arm.holzbaur.muscle.model,
                                            arm.holzbaur.muscle.constants));
}

}  // namespace

void share_model(const StudyArm& arm, PreparedArm& prepared, const MuscleRegistry& registry) {
  prepared.model = nullptr;
  if (arm.model != "jagodnik2010" || prepared.jagodnik.size() == 1) prepared.model = build_arm(arm, prepared, 0, registry);
}

StudyTrial run_study_trial(const StudyArm& arm, const PreparedArm& prepared, const MuscleRegistry& registry,
                           const Eigen::MatrixXd& G, const StudyTask& task, std::size_t i,
                           const TrialSettings& settings, SampleObserver* extra) {
  ExtraMetricsObserver more(task.target_deg * kRadPerDeg, settings.success_band_deg);
  ObserverPair tee(more, extra);
  StudyTrial t;
  const std::shared_ptr<const Model> model = prepared.model ? prepared.model : build_arm(arm, prepared, i, registry);
  t.outcome = run_movement(*model, G, task.start_deg * kRadPerDeg, task.target_deg * kRadPerDeg, settings, &tee);
  t.extra = more.metrics();
  return t;
}

void record_study_movement(const StudyArm& arm, const PreparedArm& prepared, const MuscleRegistry& registry,
                           const Eigen::MatrixXd& G, const StudyTask& task, const TrialSettings& settings,
                           const std::string& csv_path) {
  const std::shared_ptr<const Model> model = prepared.model ? prepared.model : build_arm(arm, prepared, 0, registry);
  TrajectoryRecorder rec(*model);
  run_study_trial(arm, prepared, registry, G, task, 0, settings, &rec);
  write_file_atomically(csv_path, to_csv(rec.trajectory()));
}


}  // namespace fesarm
