#include "optimisation/test_functions.h"

#include <cmath>
#include <stdexcept>

namespace fesarm {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double rosenbrock(const Eigen::VectorXd& x) {
  double f = 0.0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = 1.0 - x[i];
    f += 100.0 * a * a + b * b;
  }
  return f;
}

double rastrigin(const Eigen::VectorXd& x) {
  double f = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) f += x[i] * x[i] - 10.0 * std::cos(2.0 * kPi * x[i]);
  return f;
}

double ackley(const Eigen::VectorXd& x) {
  const double n = static_cast<double>(x.size());
  double s2 = 0.0, sc = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    s2 += x[i] * x[i];
    sc += std::cos(2.0 * kPi * x[i]);
  }
  return -20.0 * std::exp(-0.2 * std::sqrt(s2 / n)) - std::exp(sc / n) + 20.0 + std::exp(1.0);
}

double judge(const Eigen::VectorXd& x) {
  if (x.size() != 2) throw std::invalid_argument("judge: needs 2 parameters");
  static const double y[20] = {4.284, 4.149, 3.877, 0.533, 2.211, 2.389, 2.145,
                               3.231, 1.998, 1.379, 2.106, 1.428, 1.011, 2.179,
                               2.858, 1.388, 1.651, 1.593, 1.046, 2.152};
  static const double a[20] = {.286, .973, .384, .276, .973, .543, .957, .948, .543, .797,
                               .936, .889, .006, .828, .399, .617, .939, .784, .072, .889};
  static const double b[20] = {.645, .585, .310, .058, .455, .779, .259, .202, .028, .099,
                               .142, .296, .175, .180, .842, .039, .103, .620, .158, .704};
  double f = 0.0;
  for (int t = 0; t < 20; ++t) {
    const double r = x[0] + x[1] * a[t] + x[1] * x[1] * b[t] - y[t];
    f += r * r;
  }
  return f;
}

}  // namespace fesarm
