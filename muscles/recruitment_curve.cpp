#include "muscles/recruitment_curve.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fesarm {

double RecruitmentCurve::operator()(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (u <= threshold) return 0.0;
  const double x = (u - threshold) / (1.0 - threshold);
  return exponent == 1.0 ? x : std::pow(x, exponent);
}

void validate(const RecruitmentCurve& c) {
  if (!(c.threshold >= 0.0 && c.threshold < 1.0))
    throw std::invalid_argument("recruitment threshold must be in [0, 1), got " + std::to_string(c.threshold));
  if (!(c.exponent > 0.0 && std::isfinite(c.exponent)))
    throw std::invalid_argument("recruitment exponent must be positive and finite, got " + std::to_string(c.exponent));
}

RecruitedMuscle::RecruitedMuscle(std::unique_ptr<MuscleModel> inner, RecruitmentCurve curve)
    : inner_(std::move(inner)), curve_(curve) {
  if (!inner_) throw std::invalid_argument("RecruitedMuscle needs a muscle model");
  validate(curve_);
}

void RecruitedMuscle::derivatives(const double* x, double u, const MusclePathState& path,
                                  double* xdot) const {
  inner_->derivatives(x, curve_(u), path, xdot);
}

void RecruitedMuscle::residual(const double* x, const double* xdot, double u,
                               const MusclePathState& path, double* r) const {
  inner_->residual(x, xdot, curve_(u), path, r);
}

}  // namespace fesarm
