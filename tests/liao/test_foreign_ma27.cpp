// A process that holds another MA27 (here: this test binary defines
// ma27bd_, as a real HSL library linked in would): Ipopt's MA27 interface
// would call it instead of the loader's forwarding function, so the dense
// solver is refused with a message naming where ma27bd_ comes from, never
// silently replaced; MUMPS still runs. (Its own binary: the definition
// below takes over ma27bd_ for the whole process.)
#include <catch2/catch.hpp>

#include <stdexcept>

#include "optimisation/ipopt_problem.h"

extern "C" void ma27bd_(int*, int*, const int*, const int*, double*, int*, int*, int*, int*, int*, int*, int*, int*,
                        double*, int* INFO) {
  INFO[0] = -99;  // never a factorisation
}

using namespace fesarm;

TEST_CASE("liao_dense_ma27_refuses_a_foreign_ma27_in_the_process", "[liao][ipopt][dense_ma27]") {
  IpoptProblem p;  // min (x - 2)^2, 0 <= x <= 10
  p.x_lower = Eigen::VectorXd::Constant(1, 0.0);
  p.x_upper = Eigen::VectorXd::Constant(1, 10.0);
  p.x0 = Eigen::VectorXd::Constant(1, 5.0);
  p.g_lower = p.g_upper = Eigen::VectorXd(0);
  p.f = [](const Eigen::VectorXd& x) { return (x(0) - 2) * (x(0) - 2); };
  p.grad_f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, 2 * (x(0) - 2)); };
  p.g = [](const Eigen::VectorXd&) { return Eigen::VectorXd(0); };
  p.jac_g = [](const Eigen::VectorXd&) { return Eigen::MatrixXd(0, 1); };
  IpoptSettings s;
  s.linear_solver = IpoptLinearSolver::dense;
  CHECK_THROWS_AS(solve_with_ipopt(p, s), std::runtime_error);
  CHECK_THROWS_WITH(solve_with_ipopt(p, s), Catch::Contains("ma27bd_") && Catch::Contains("another MA27") &&
                                                Catch::Contains("test_foreign_ma27") &&
                                                Catch::Contains("ipopt.linear_solver"));
  s.linear_solver = IpoptLinearSolver::mumps;
  const IpoptOutcome m = solve_with_ipopt(p, s);
  CHECK(m.success);
  CHECK(m.linear_solver == "mumps");
  REQUIRE(m.x.size() == 1);
  CHECK(m.x(0) == Approx(2.0).margin(1e-6));
}
