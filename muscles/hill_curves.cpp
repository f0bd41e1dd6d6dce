#include "muscles/hill_curves.h"

#include <cmath>

namespace fesarm::hill {

double force_length(double lce_norm, double width) {
  const double z = (lce_norm - 1.0) / width;
  return std::exp(-z * z);
}

double eccentric_c3(const ForceVelocityConstants& fv) {
  return fv.vmax * fv.A * (fv.gmax - 1.0) / (fv.A + 1.0);
}

double force_velocity(double v, const ForceVelocityConstants& fv) {
  if (v < 0.0) return (fv.vmax + v) / (fv.vmax - v / fv.A);
  const double c3 = eccentric_c3(fv);
  return (fv.gmax * v + c3) / (v + c3);
}

double force_velocity_slope(double v, const ForceVelocityConstants& fv) {
  if (v < 0.0) {
    const double den = fv.vmax - v / fv.A;
    return (den + (fv.vmax + v) / fv.A) / (den * den);
  }
  const double c3 = eccentric_c3(fv);
  const double den = v + c3;
  return (fv.gmax * den - (fv.gmax * v + c3)) / (den * den);
}

double tendon_force(double x, const TendonConstants& t) {
  return x > 0.0 ? x * (t.k1_per_m + t.kSEE_per_m2 * x) : 0.0;
}

double tendon_stiffness_per_m(double x, const TendonConstants& t) {
  return x > 0.0 ? t.k1_per_m + 2.0 * t.kSEE_per_m2 * x : 0.0;
}

namespace {
// Root of a2 v^2 + a1 v + a0 = 0 chosen by `want_larger`, computed without
// cancellation (a2 is tiny: the damping is 0.001).
double stable_root(double a2, double a1, double a0, bool want_larger) {
  const double disc = std::sqrt(std::fmax(a1 * a1 - 4.0 * a2 * a0, 0.0));
  // q = -(a1 + sign(a1) disc)/2 ; roots q/a2 and a0/q
  const double q = -0.5 * (a1 + std::copysign(disc, a1));
  const double r1 = q / a2;
  const double r2 = (q != 0.0) ? a0 / q : 0.0;
  return want_larger ? std::fmax(r1, r2) : std::fmin(r1, r2);
}
}  // namespace

double solve_fibre_velocity(double f_see, double c, double b,
                            const ForceVelocityConstants& fv) {
  if (f_see >= c) {
    // Lengthening: f(v + c3) = c (gmax v + c3) + b v (v + c3)
    //   b v^2 + (b c3 + c gmax - f) v + c3 (c - f) = 0, root >= 0.
    const double c3 = eccentric_c3(fv);
    return stable_root(b, b * c3 + c * fv.gmax - f_see, c3 * (c - f_see), true);
  }
  // Shortening: f (Vmax - v/A) = c (Vmax + v) + b v (Vmax - v/A)
  //   (b/A) v^2 - (c + b Vmax + f/A) v - Vmax (c - f) = 0, root in (-Vmax, 0).
  return stable_root(b / fv.A, -(c + b * fv.vmax + f_see / fv.A),
                     -fv.vmax * (c - f_see), false);
}

}  // namespace fesarm::hill
