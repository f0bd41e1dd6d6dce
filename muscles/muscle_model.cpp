#include "muscles/muscle_model.h"

#include <vector>

namespace fesarm {

void MuscleModel::residual(const double* x, const double* xdot, double excitation,
                           const MusclePathState& path, double* r) const {
  const int n = num_states();
  std::vector<double> f(static_cast<std::size_t>(n));  // default path: not hot
  derivatives(x, excitation, path, f.data());
  for (int i = 0; i < n; ++i) r[i] = xdot[i] - f[static_cast<std::size_t>(i)];
}

}  // namespace fesarm
