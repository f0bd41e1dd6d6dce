#pragma once
// Short-range stiffness (SRS) of a muscle-tendon unit (Liao et al. eqs. 6-7;
// Cui et al. 2008; Zajac 1989). Free functions, SI units, no state.
//   fibre SRS     k_m = gamma * f / L0                       (eq. 7)
//   tendon        k_t = (F0 / l_ts) * dF~/de (F~ = f / F0)    (Zajac curve)
//   series        k   = k_m k_t / (k_m + k_t)                (eq. 6)
#include <utility>
#include <vector>

namespace fesarm {

constexpr double kCuiSrsGamma = 23.4;  // dimensionless (Cui 2008)

// The Zajac/Delp generic tendon force-strain table (strain, F/F0).
const std::vector<std::pair<double, double>>& zajac_tendon_table();

// Normalised tendon stiffness dF~/de (per unit strain) at normalised force
// F~ >= 0. Toe region: F~ = A (exp(k e) - 1) has dF~/de = k (F~ + A), linear
// in F~; (k A, k) are least-squares fitted to the table's secant slopes. The
// linear region has slope 37.5. The two are joined by a smooth minimum
// (width 0.5 per unit strain) so the stiffness is C-infinity in the force.
double zajac_tendon_normalised_stiffness(double normalised_force);
// d/dF~ of the above.
double zajac_tendon_normalised_stiffness_derivative(double normalised_force);

struct SrsMuscleParams {
  double max_isometric_force_N = 0;   // F0 that normalises the tendon curve
  double optimal_fibre_length_m = 0;  // L0
  double tendon_slack_length_m = 0;   // l_ts
  double gamma = kCuiSrsGamma;
};

// k_m (N/m) of eq. (7) at fibre force f (N).
double srs_fibre_stiffness_N_per_m(const SrsMuscleParams& p, double force_N);
// k_t (N/m) at tendon force f (N).
double tendon_stiffness_N_per_m(const SrsMuscleParams& p, double force_N);
// k_SRS (N/m) of eq. (6); 0 at f = 0. Optionally d k_SRS / d f (1/m).
double srs_muscle_tendon_stiffness_N_per_m(const SrsMuscleParams& p, double force_N,
                                           double* d_dforce_per_m = nullptr);

}  // namespace fesarm
