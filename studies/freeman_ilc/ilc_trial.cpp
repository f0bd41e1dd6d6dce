#include "studies/freeman_ilc/ilc_trial.h"

#include <cmath>
#include <random>
#include <sstream>

#include "engine/simulate.h"
#include "arm_models/freeman/freeman_closed_form.h"
#include "studies/freeman_ilc/engine_trial.h"

namespace fesarm {

std::unique_ptr<FreemanTricepsMuscle> make_freeman_triceps_muscle(const FreemanTricepsConstants& k) {
  return std::make_unique<FreemanTricepsMuscle>(MuscleParameters{"triceps", k.torque_max_Nm / k.moment_arm_m,
                                                                 k.moment_arm_m, k.length_at_zero_m},
                                                k);
}

FreemanContext::FreemanContext(const FreemanStudy& s)
    : study(s),
      triceps(make_freeman_triceps_muscle(s.triceps)),
      model(make_freeman_study_model(s)),
      reference(make_reference(s.arm, s.reference, s.ilc.sample_time_s)),
      robot(s.arm, reference, s.robot),
      feedback(design_closed_loop(s.design, s.matched_ratio_s())) {}

LinearisingPD make_trial_feedback(const FreemanContext& ctx, const Eigen::VectorXd& v) {
  const FreemanStudy& s = ctx.study;
  const int N = ctx.reference.N;
  if (v.size() != N) throw std::invalid_argument("ILC input has the wrong length");
  std::vector<double> vv(v.data(), v.data() + N);
  vv.push_back(v[N - 1]);
  return LinearisingPD(s.arm, s.triceps_model, s.elbow_friction_model, ctx.feedback.Kp, ctx.feedback.Kd, vv,
                       ctx.reference.Ts_s);
}

namespace {
// The trial's record from the engine's samples: coordinates ϑu, ϑf, the FES
// law's v, excitation and w, the triceps torque T_β = F r (eq. 9), the hand
// error, and the error e = ϑf* - (ϑf + noise) the ILC update sees.
class TrialRecorder final : public SampleObserver {
 public:
  TrialRecorder(const FreemanContext& ctx, const LinearisingPD& fes, double noise_std_rad, std::mt19937_64& rng,
                TrialResult& r, SampleObserver* next)
      : ctx_(ctx), fes_(fes), noise_std_rad_(noise_std_rad), rng_(rng), r_(r), next_(next) {}
  void on_sample(double t, const ArmSystem& system, const double* y) override {
    const Reference& ref = ctx_.reference;
    const long k = std::lround(t / ref.Ts_s);
    const Data& d = system.data();
    const double thu = d.coordinates.c[0], thf = d.coordinates.c[1], thf_dot = d.coordinates.cdot[1];
    r_.t_s[k] = ref.t_s[static_cast<std::size_t>(k)];
    r_.thu[k] = thu;
    r_.thf[k] = thf;
    r_.v[k] = fes_.v_rad(t, k);  // the segment t_k opens (as the engine's sample, simulate())
    r_.excitation[k] = d.excitation[0];
    r_.T_beta_Nm[k] = d.muscle_force_N[0] * ctx_.study.triceps.moment_arm_m;  // F = T_β / r
    r_.w_Nm[k] = fes_.w_Nm(t, thf, thf_dot, k);
    const Eigen::Vector2d xr(ref.x(k, 0), ref.x(k, 1));
    const Eigen::Vector2d x = freeman_hand_position(ctx_.study.arm, Eigen::Vector2d(thu, thf));
    r_.hand_error_mm[k] = 1000.0 * (xr - x).norm();
    if (k > 0) {
      const double noise = noise_std_rad_ > 0.0 ? noise_std_rad_ * normal_(rng_) : 0.0;
      r_.e_rad[k - 1] = ref.q(k, 1) - (thf + noise);
      sum_hand_ += r_.hand_error_mm[k] * r_.hand_error_mm[k];
      sum_thf_ += std::pow(ref.q(k, 1) - thf, 2);
    }
    if (next_) next_->on_sample(t, system, y);
  }
  double sum_hand_ = 0, sum_thf_ = 0;

 private:
  const FreemanContext& ctx_;
  const LinearisingPD& fes_;
  double noise_std_rad_;
  std::mt19937_64& rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  TrialResult& r_;
  SampleObserver* next_;
};
}  // namespace

TrialResult run_trial(const FreemanContext& ctx, const Eigen::VectorXd& v, int trial,
                      const std::function<bool()>& stop_requested, SampleObserver* observer) {
  const FreemanStudy& s = ctx.study;
  const int N = ctx.reference.N;
  const LinearisingPD fes = make_trial_feedback(ctx, v);
  const Perturbations& pb = s.perturbations;
  std::mt19937_64 rng(static_cast<unsigned long>(pb.seed) * 1000003ul + static_cast<unsigned long>(trial));
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * M_PI);
  FreemanTrialInputs in;
  in.fes = &fes;
  std::unique_ptr<FreemanDisturbance> disturbance;
  if (pb.disturbance_Nm > 0.0) {
    disturbance = std::make_unique<FreemanDisturbance>(pb.disturbance_Nm, pb.disturbance_frequency_Hz, uniform(rng));
    in.extra = disturbance.get();
  }
  const double strength_scale = std::pow(1.0 - pb.fatigue_per_trial, trial);
  std::shared_ptr<const Model> fatigued;  // the triceps at strength_scale (make_freeman_study_model)
  if (strength_scale != 1.0) {
    fatigued = make_freeman_study_model(s, strength_scale);
    in.model = fatigued.get();
  }
  TrialResult r;
  r.trial = trial;
  for (Eigen::VectorXd* vec : {&r.t_s, &r.thu, &r.thf, &r.v, &r.excitation, &r.T_beta_Nm, &r.w_Nm, &r.hand_error_mm})
    vec->resize(N + 1);
  r.e_rad.resize(N);
  TrialRecorder recorder(ctx, fes, pb.noise_std_deg * M_PI / 180.0, rng, r, observer);
  r.stats = simulate_freeman_trial(ctx, in, &recorder, stop_requested);
  r.rms_hand_error_mm = std::sqrt(recorder.sum_hand_ / N);
  r.rms_thf_error_deg = std::sqrt(recorder.sum_thf_ / N) * 180.0 / M_PI;
  r.l2_thf_error_rad = std::sqrt(recorder.sum_thf_);
  r.integrator_steps = r.stats.integrator.steps;
  return r;
}

std::string trial_csv(const TrialResult& r, const Reference& ref) {
  std::ostringstream o;
  o.precision(10);
  o << "time_s,thu_ref_rad,thf_ref_rad,thu_rad,thf_rad,v_rad,excitation,T_beta_Nm,w_Nm,hand_error_mm\n";
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k)
    o << r.t_s[k] << ',' << ref.q(k, 0) << ',' << ref.q(k, 1) << ',' << r.thu[k] << ',' << r.thf[k] << ','
      << r.v[k] << ',' << r.excitation[k] << ',' << r.T_beta_Nm[k] << ',' << r.w_Nm[k] << ','
      << r.hand_error_mm[k] << '\n';
  return o.str();
}

}  // namespace fesarm
