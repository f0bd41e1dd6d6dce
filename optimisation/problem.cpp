#include "optimisation/problem.h"

#include <cmath>
#include <stdexcept>

namespace fesarm {

bool Bounds::contains(const Eigen::VectorXd& x) const {
  if (x.size() != lower.size()) return false;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!(x[i] >= lower[i] && x[i] <= upper[i])) return false;
  return true;
}

void validate(const Bounds& b) {
  if (b.lower.size() == 0) throw std::invalid_argument("bounds: dimension is 0");
  if (b.lower.size() != b.upper.size())
    throw std::invalid_argument("bounds: lower has " + std::to_string(b.lower.size()) +
                                " entries, upper " + std::to_string(b.upper.size()));
  for (Eigen::Index i = 0; i < b.lower.size(); ++i) {
    if (!std::isfinite(b.lower[i]) || !std::isfinite(b.upper[i]) || !(b.lower[i] < b.upper[i]))
      throw std::invalid_argument("bounds: coordinate " + std::to_string(i) +
                                  " needs finite lower < upper, got [" +
                                  std::to_string(b.lower[i]) + ", " + std::to_string(b.upper[i]) + "]");
  }
}

void validate_point_in(const Bounds& b, const Eigen::VectorXd& x, const std::string& what) {
  validate(b);
  if (x.size() != b.lower.size())
    throw std::invalid_argument(what + " has " + std::to_string(x.size()) +
                                " entries, the bounds " + std::to_string(b.lower.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!(x[i] >= b.lower[i] && x[i] <= b.upper[i]))
      throw std::invalid_argument(what + "[" + std::to_string(i) + "] = " + std::to_string(x[i]) +
                                  " is outside the bounds [" + std::to_string(b.lower[i]) + ", " +
                                  std::to_string(b.upper[i]) + "]");
}

namespace {
const char* const kReasonNames[] = {"goffe_eps", "min_temperature", "max_evaluations",
                                    "target_reached", "tolx", "tolfun",
                                    "ill_conditioned", "interrupted"};
}

std::string to_string(StopReason r) { return kReasonNames[static_cast<int>(r)]; }

StopReason stop_reason_from_string(const std::string& s) {
  for (int i = 0; i < 8; ++i)
    if (s == kReasonNames[i]) return static_cast<StopReason>(i);
  throw std::invalid_argument("unknown stop reason '" + s + "'");
}

}  // namespace fesarm
