#include "muscles/short_range_stiffness.h"

#include <cmath>
#include <stdexcept>

namespace fesarm {

const std::vector<std::pair<double, double>>& zajac_tendon_table() {
  static const std::vector<std::pair<double, double>> table = {
      {0.0, 0.0},       {0.00131, 0.0108}, {0.00281, 0.0257}, {0.00431, 0.0435}, {0.00581, 0.0652},
      {0.00731, 0.0915}, {0.00881, 0.123}, {0.0103, 0.161},   {0.0118, 0.208},   {0.0123, 0.227}};
  return table;
}

namespace {
constexpr double kLinearSlope = 37.5;  // F0 per unit strain (REFERENCE §3)
constexpr double kBlendWidth = 0.5;

struct ToeFit {
  double c0, c1;  // dF~/de = c0 + c1 F~
};

// Least squares of the secant slopes against the mid-interval force.
ToeFit fit_toe() {
  const auto& t = zajac_tendon_table();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double slope = (t[i].second - t[i - 1].second) / (t[i].first - t[i - 1].first);
    const double f = 0.5 * (t[i].second + t[i - 1].second);
    sx += f; sy += slope; sxx += f * f; sxy += f * slope; ++n;
  }
  const double c1 = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - c1 * sx) / n, c1};
}

const ToeFit& toe() {
  static const ToeFit fit = fit_toe();
  return fit;
}

// smooth min(a, b) = (a + b - sqrt((a - b)^2 + w^2)) / 2
double smooth_min(double a, double b, double* da) {
  const double d = a - b, s = std::sqrt(d * d + kBlendWidth * kBlendWidth);
  if (da) *da = 0.5 * (1.0 - d / s);
  return 0.5 * (a + b - s);
}
}  // namespace

double zajac_tendon_normalised_stiffness(double normalised_force) {
  const double f = std::max(normalised_force, 0.0);
  return smooth_min(toe().c0 + toe().c1 * f, kLinearSlope, nullptr);
}

double zajac_tendon_normalised_stiffness_derivative(double normalised_force) {
  if (normalised_force < 0) return 0.0;
  double da = 0;
  smooth_min(toe().c0 + toe().c1 * normalised_force, kLinearSlope, &da);
  return da * toe().c1;
}

double srs_fibre_stiffness_N_per_m(const SrsMuscleParams& p, double force_N) {
  if (!(p.optimal_fibre_length_m > 0)) throw std::invalid_argument("SRS: optimal fibre length must be > 0");
  return p.gamma * force_N / p.optimal_fibre_length_m;  // eq. (7)
}

double tendon_stiffness_N_per_m(const SrsMuscleParams& p, double force_N) {
  if (!(p.max_isometric_force_N > 0) || !(p.tendon_slack_length_m > 0))
    throw std::invalid_argument("SRS: F0 and tendon slack length must be > 0");
  return p.max_isometric_force_N / p.tendon_slack_length_m *
         zajac_tendon_normalised_stiffness(force_N / p.max_isometric_force_N);
}

double srs_muscle_tendon_stiffness_N_per_m(const SrsMuscleParams& p, double force_N, double* d_dforce_per_m) {
  const double km = srs_fibre_stiffness_N_per_m(p, force_N);
  const double kt = tendon_stiffness_N_per_m(p, force_N);
  const double dkm = p.gamma / p.optimal_fibre_length_m;
  const double dkt = zajac_tendon_normalised_stiffness_derivative(force_N / p.max_isometric_force_N) /
                     p.tendon_slack_length_m;
  const double s = km + kt;
  if (d_dforce_per_m) *d_dforce_per_m = (dkm * kt * kt + dkt * km * km) / (s * s);
  return km * kt / s;  // eq. (6)
}

}  // namespace fesarm
