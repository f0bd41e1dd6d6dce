#include "studies/freeman_ilc/reference_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "arm_models/freeman/freeman_closed_form.h"

namespace fesarm {

namespace {
double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  const std::size_t n = xs.size();
  std::size_t i;
  if (x <= xs.front()) i = 0;
  else if (x >= xs.back()) i = n - 2;
  else i = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin()) - 1;
  const double w = (x - xs[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + w * (ys[i + 1] - ys[i]);
}
}  // namespace

double Reference::psi(double thf) const {
  return interp(psi_thf, psi_thu, std::clamp(thf, psi_thf.front(), psi_thf.back()));  // constant beyond the ends
}

double Reference::psi_slope(double thf) const {
  const double h = 1e-4;
  return (psi(thf + h) - psi(thf - h)) / (2 * h);
}

Reference make_reference(const FreemanArmParameters& arm, const ReferenceSettings& s, double Ts) {
  if (!(s.start_reach_fraction > 0 && s.start_reach_fraction < s.end_reach_fraction && s.end_reach_fraction < 1.0))
    throw std::invalid_argument("reference: need 0 < start_reach_fraction < end_reach_fraction < 1");
  if (!(s.move_s > 0 && s.wait_s >= 0 && Ts > 0 && Ts < s.move_s))
    throw std::invalid_argument("reference: need move_s > 0, wait_s >= 0, 0 < sample_time < move_s");
  const double R = freeman_max_reach_m(arm);
  const double ang = s.angle_from_y_deg * M_PI / 180.0;
  const Eigen::Vector2d d(std::sin(ang), std::cos(ang)), n(std::cos(ang), -std::sin(ang));
  const double r0 = s.start_reach_fraction * R, r1 = s.end_reach_fraction * R;
  const Eigen::Vector2d c = 0.5 * (r0 + r1) * d;
  const double a = 0.5 * (r1 - r0), b = s.semi_minor_m;
  auto point = [&](double phi) -> Eigen::Vector2d {
    return c - a * std::cos(phi) * d + s.bulge_sign * b * std::sin(phi) * n;
  };
  // arc-length table for constant speed
  const int M = 20000;
  std::vector<double> phis(M + 1), arc(M + 1, 0.0);
  for (int i = 0; i <= M; ++i) {
    phis[i] = M_PI * i / M;
    if (i > 0) arc[i] = arc[i - 1] + (point(phis[i]) - point(phis[i - 1])).norm();
  }
  Reference ref;
  ref.Ts_s = Ts;
  ref.N = static_cast<int>(std::lround((s.wait_s + s.move_s) / Ts));
  ref.q.resize(ref.N + 1, 2);
  ref.x.resize(ref.N + 1, 2);
  for (int k = 0; k <= ref.N; ++k) {
    const double t = k * Ts;
    ref.t_s.push_back(t);
    const double frac = std::clamp((t - s.wait_s) / s.move_s, 0.0, 1.0);
    const double phi = interp(arc, phis, frac * arc.back());
    const Eigen::Vector2d x = point(phi);
    ref.x.row(k) = x.transpose();
    ref.q.row(k) = freeman_inverse_kinematics(arm, x).transpose();
  }
  // Ψ from the movement: both angles must be monotone
  std::vector<std::pair<double, double>> pairs;
  ref.curve_x.resize(401, 2);
  for (int i = 0; i <= 400; ++i) {
    const Eigen::Vector2d x = point(M_PI * i / 400);
    const Eigen::Vector2d q = freeman_inverse_kinematics(arm, x);
    pairs.emplace_back(q[1], q[0]);
    ref.curve_x.row(i) = x.transpose();
    ref.curve_thu.push_back(q[0]);
    ref.curve_thf.push_back(q[1]);
  }
  const double sf = pairs.back().first > pairs.front().first ? 1.0 : -1.0;
  // Ψ(ϑf) is a function when ϑf* is strictly monotone. (A half ellipse has
  // its tangent perpendicular to the chord at both ends, where the reach --
  // hence ϑf -- is stationary, so ϑu* reverses near one end: sec. 4 point 1
  // holds only approximately; docs/freeman_ilc.md.)
  for (std::size_t i = 1; i < pairs.size(); ++i)
    if (sf * (pairs[i].first - pairs[i - 1].first) <= 0)
      throw std::invalid_argument("reference: ϑf* must be strictly monotone (Freeman sec. 4 point 1)");
  std::sort(pairs.begin(), pairs.end());
  for (const auto& pr : pairs) {
    ref.psi_thf.push_back(pr.first);
    ref.psi_thu.push_back(pr.second);
  }
  return ref;
}

}  // namespace fesarm
