#pragma once
// Normalised Hill-muscle curves of the McLean 2003 / van den Bogert model
// used by Jagodnik 2010 (REFERENCE.md §1). Forces are in units of Fmax,
// fibre lengths in units of Lceopt, fibre velocities in Lceopt/s
// (negative = shortening).

namespace fesarm::hill {

struct ForceVelocityConstants {
  double A = 0.25;      // curvature of the shortening (Hill) branch
  double gmax = 1.5;    // eccentric force plateau, x isometric
  double vmax = 10.0;   // maximum shortening velocity, Lceopt/s
};

// F1 = exp(-((Lce - 1)/W)^2)
double force_length(double lce_norm, double width);

// F2(v): shortening (Vmax + v)/(Vmax - v/A); lengthening
// (gmax v + c3)/(v + c3), c3 = Vmax A (gmax - 1)/(A + 1), which makes the
// slope continuous at v = 0.
double force_velocity(double v, const ForceVelocityConstants& fv);
double force_velocity_slope(double v, const ForceVelocityConstants& fv);
double eccentric_c3(const ForceVelocityConstants& fv);

// Series elastic element, normalised: x = tendon elongation (m),
// Fsee = k1 x + kSEE x^2 for x > 0, 0 otherwise.
struct TendonConstants {
  double k1_per_m;      // small linear term (Fmax/m)
  double kSEE_per_m2;   // 1/(umax Lslack)^2 so that Fsee(umax Lslack) ~ 1
};
double tendon_force(double elongation_m, const TendonConstants& t);
double tendon_stiffness_per_m(double elongation_m, const TendonConstants& t);

// Solve the Hill balance  f_see = c F2(v) + b v  for v, with c = a F1 >= 0
// (isometric CE force) and b > 0 the parallel damping (Fmax s/Lceopt).
// Closed form on each branch (a quadratic); f_see >= c picks lengthening.
double solve_fibre_velocity(double f_see, double c, double damping,
                            const ForceVelocityConstants& fv);

}  // namespace fesarm::hill
