#pragma once
// A static recruitment curve between the stimulation a controller commands
// and the excitation the muscle receives: with surface or implanted FES
// electrodes, no motor units are recruited below a threshold stimulation,
// and recruitment grows non-linearly above it (e.g. Durfee & MacLean 1989).
// Jagodnik 2010 uses u directly (identity, the default); this is a
// sensitivity option for the constants the paper does not give:
//   u_eff = ((clip(u, 0, 1) - u_th) / (1 - u_th))^p   for u > u_th, else 0.
// Any muscle model can be wrapped (RecruitedMuscle); only the excitation
// passed to derivatives() and residual() changes.
#include <memory>

#include "muscles/muscle_model.h"

namespace fesarm {

struct RecruitmentCurve {
  double threshold = 0.0;  // u_th, stimulation below which nothing is recruited, in [0, 1)
  double exponent = 1.0;   // p > 0; 1 = linear above the threshold
  bool is_identity() const { return threshold == 0.0 && exponent == 1.0; }
  double operator()(double stimulation) const;
};

// Throws std::invalid_argument naming the field for an out-of-range curve.
void validate(const RecruitmentCurve& curve);

class RecruitedMuscle final : public MuscleModel {
 public:
  RecruitedMuscle(std::unique_ptr<MuscleModel> inner, RecruitmentCurve curve);

  const MuscleModel& inner() const { return *inner_; }
  const RecruitmentCurve& curve() const { return curve_; }

  std::string_view type_name() const override { return inner_->type_name(); }
  const MuscleParameters& parameters() const override { return inner_->parameters(); }
  int num_states() const override { return inner_->num_states(); }
  std::vector<std::string> state_names() const override { return inner_->state_names(); }
  void derivatives(const double* x, double excitation, const MusclePathState& path,
                   double* xdot) const override;
  void residual(const double* x, const double* xdot, double excitation,
                const MusclePathState& path, double* r) const override;
  double force_N(const double* x, const MusclePathState& path) const override {
    return inner_->force_N(x, path);
  }
  double force_and_derivatives(const double* x, double u, const MusclePathState& path,
                               double* xdot) const override {
    return inner_->force_and_derivatives(x, curve_(u), path, xdot);
  }
  double force_length_derivative_N_per_m(const double* x, const MusclePathState& path) const override {
    return inner_->force_length_derivative_N_per_m(x, path);
  }
  void equilibrium_states(double activation, double length_m, double* x) const override {
    inner_->equilibrium_states(activation, length_m, x);
  }
  MuscleOutputs outputs(const double* x, const MusclePathState& path) const override {
    return inner_->outputs(x, path);
  }
  double activation_output(const double* x, const MusclePathState& path) const override {
    return inner_->activation_output(x, path);
  }

 private:
  std::unique_ptr<MuscleModel> inner_;
  RecruitmentCurve curve_;
};

}  // namespace fesarm
