#pragma once
// Standard test functions with known minima, for the optimiser tests and
// benchmarks.
#include <Eigen/Core>

namespace fesarm {

// Rosenbrock: sum_i 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2; f* = 0 at (1, ..., 1).
double rosenbrock(const Eigen::VectorXd& x);
// Rastrigin: 10 n + sum_i x_i^2 - 10 cos(2 pi x_i); f* = 0 at 0 (usual box [-5.12, 5.12]^n).
double rastrigin(const Eigen::VectorXd& x);
// Ackley (a = 20, b = 0.2, c = 2 pi); f* = 0 at 0 (usual box [-32.768, 32.768]^n).
double ackley(const Eigen::VectorXd& x);
// Judge et al., The Theory and Practice of Econometrics, 2nd ed. 1985,
// pp. 956-7, the example of Goffe et al. 1994 (data as in SIMANN's FCN):
// sum_t (x1 + x2 a_t + x2^2 b_t - y_t)^2 over 20 observations. Global minimum
// f = 16.0817 at (0.864, 1.23); second local minimum f = 20.48234 at
// (2.498571, -0.9826092) (J. Wild's correction of the SIMANN comment, which
// gives the saddle f = 20.9805 at (2.35, -0.319)).
double judge(const Eigen::VectorXd& x);

}  // namespace fesarm
