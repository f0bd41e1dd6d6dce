#pragma once
// Hill muscle of McLean, Su & van den Bogert 2003 as used by Jagodnik &
// van den Bogert 2010 (REFERENCE.md §1): states activation a and normalised
// contractile-element length Lce; CE with force-length and force-velocity
// properties, a parallel damper, a nonlinear series elastic element; no
// parallel elastic element (Jagodnik 2010 §2.1).
#include "muscles/hill_curves.h"
#include "muscles/muscle_model.h"
#include "muscles/muscle_registry.h"

namespace fesarm {

struct McLean2003Constants {
  double fl_width = 0.56;                 // W
  double tendon_strain_at_fmax = 0.04;    // umax
  double activation_time_s = 0.05;        // Tact
  double deactivation_time_s = 0.06;      // Tdeact
  double damping = 0.001;                 // b, Fmax s/Lceopt
  double tendon_linear_stiffness_per_m = 0.01;  // k1, Fmax/m
  hill::ForceVelocityConstants fv;        // A, gmax, Vmax
};

class McLean2003Muscle final : public MuscleModel {
 public:
  static constexpr const char* kTypeName = "mclean2003";
  static MuscleTypeInfo type_info();  // constants, defaults, sources

  McLean2003Muscle(MuscleParameters params, McLean2003Constants constants);

  std::string_view type_name() const override { return kTypeName; }
  const MuscleParameters& parameters() const override { return params_; }
  const McLean2003Constants& constants() const { return k_; }
  int num_states() const override { return 2; }
  std::vector<std::string> state_names() const override;
  void derivatives(const double* x, double excitation, const MusclePathState& path,
                   double* xdot) const override;
  void residual(const double* x, const double* xdot, double excitation,
                const MusclePathState& path, double* r) const override;
  double force_and_derivatives(const double* x, double excitation, const MusclePathState& path,
                               double* xdot) const override;
  double force_N(const double* x, const MusclePathState& path) const override;
  double force_length_derivative_N_per_m(const double* x, const MusclePathState& path) const override;
  void equilibrium_states(double activation, double length_m, double* x) const override;
  MuscleOutputs outputs(const double* x, const MusclePathState& path) const override;
  double activation_output(const double* x, const MusclePathState&) const override { return x[0]; }

  // Normalised series-elastic force at fibre length lce (Lceopt units).
  double tendon_force_norm(double lce_norm, double length_m) const;

 private:
  double activation_rate(double a, double u) const;
  MuscleParameters params_;
  McLean2003Constants k_;
  hill::TendonConstants tendon_;
};

}  // namespace fesarm
