// The dense Ipopt wrapper (optimisation/ipopt_problem.*) on its own: a QP
// with a known solution, an iteration limit and an infeasible problem, each
// reported with Ipopt's status (the Liao controllers rely on this).
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <chrono>
#include <thread>
#include <vector>

#include <coin/IpUtils.hpp>

#include "optimisation/ipopt_clock.h"
#include "optimisation/ipopt_problem.h"

using namespace fesarm;

namespace {

IpoptProblem qp() {
  // min (x0 - 3)^2 + (x1 - 2)^2 + x2^2
  //   s.t. x0 + x1 + x2 >= 6,  x0 - x1 = 1,  -10 <= x <= 10, x0 <= 3.2
  // (the unconstrained optimum (3, 2, 0) violates the sum: 5 < 6)
  IpoptProblem p;
  p.x_lower = Eigen::Vector3d(-10, -10, -10);
  p.x_upper = Eigen::Vector3d(3.2, 10, 10);
  p.x0 = Eigen::Vector3d(0, 0, 0);
  p.g_lower = Eigen::Vector2d(6, 1);
  p.g_upper = Eigen::Vector2d(1e20, 1);
  p.f = [](const Eigen::VectorXd& x) { return std::pow(x(0) - 3, 2) + std::pow(x(1) - 2, 2) + x(2) * x(2); };
  p.grad_f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(Eigen::Vector3d(2 * (x(0) - 3), 2 * (x(1) - 2), 2 * x(2))); };
  p.g = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(Eigen::Vector2d(x.sum(), x(0) - x(1))); };
  p.jac_g = [](const Eigen::VectorXd&) {
    Eigen::MatrixXd J(2, 3);
    J << 1, 1, 1, 1, -1, 0;
    return J;
  };
  return p;
}

}  // namespace

TEST_CASE("liao_ipopt_problem_solves_a_qp_with_known_solution", "[liao][ipopt]") {
  // Known solution (by hand): with x1 = x0 - 1 and x2 = 6 - x0 - x1 = 7 - 2 x0
  // the objective is (x0-3)^2 + (x0-3)^2 + (7-2x0)^2, minimal at
  // 4(x0-3) - 4(7-2x0) = 0 -> x0 = 10/3 > 3.2: the bound x0 <= 3.2 is active,
  // so x = (3.2, 2.2, 0.6), objective 0.04 + 0.04 + 0.36 = 0.44.
  const IpoptOutcome o = solve_with_ipopt(qp());
  INFO(o.status_name);
  CHECK(o.status_name == "Solve_Succeeded");
  CHECK(o.status == 0);
  CHECK(o.success);
  REQUIRE(o.x.size() == 3);
  CHECK(o.x(0) == Approx(3.2).margin(1e-6));
  CHECK(o.x(1) == Approx(2.2).margin(1e-6));
  CHECK(o.x(2) == Approx(0.6).margin(1e-6));
  CHECK(o.objective == Approx(0.44).margin(1e-6));
  REQUIRE(o.g.size() == 2);
  CHECK(o.g(0) == Approx(6.0).margin(1e-6));
  CHECK(o.g(1) == Approx(1.0).margin(1e-6));
  CHECK(o.max_constraint_violation < 1e-7);
  CHECK(o.iterations > 0);
  // without the bound the interior optimum x0 = 10/3 is found
  IpoptProblem p = qp();
  p.x_upper(0) = 10;
  const IpoptOutcome u = solve_with_ipopt(p);
  CHECK(u.status_name == "Solve_Succeeded");
  CHECK(u.x(0) == Approx(10.0 / 3).margin(1e-6));
  CHECK(u.x(2) == Approx(1.0 / 3).margin(1e-6));
}

TEST_CASE("liao_ipopt_problem_reports_the_iteration_limit", "[liao][ipopt]") {
  // Rosenbrock from (-1.2, 1) needs tens of iterations; 3 are not enough
  IpoptProblem p;
  p.x_lower = Eigen::Vector2d(-5, -5);
  p.x_upper = Eigen::Vector2d(5, 5);
  p.x0 = Eigen::Vector2d(-1.2, 1.0);
  p.g_lower = p.g_upper = Eigen::VectorXd(0);
  p.f = [](const Eigen::VectorXd& x) { return 100 * std::pow(x(1) - x(0) * x(0), 2) + std::pow(1 - x(0), 2); };
  p.grad_f = [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(Eigen::Vector2d(-400 * x(0) * (x(1) - x(0) * x(0)) - 2 * (1 - x(0)),
                                           200 * (x(1) - x(0) * x(0))));
  };
  p.g = [](const Eigen::VectorXd&) { return Eigen::VectorXd(0); };
  p.jac_g = [](const Eigen::VectorXd&) { return Eigen::MatrixXd(0, 2); };
  IpoptSettings s;
  s.max_iter = 3;
  const IpoptOutcome o = solve_with_ipopt(p, s);
  CHECK(o.status_name == "Maximum_Iterations_Exceeded");
  CHECK_FALSE(o.success);
  CHECK(o.iterations == 3);
  REQUIRE(o.x.size() == 2);
  CHECK((o.x - Eigen::Vector2d(1, 1)).norm() > 1e-3);  // not at the minimum
  // with enough iterations the same problem is solved (the limit was the cause)
  s.max_iter = 500;
  const IpoptOutcome f = solve_with_ipopt(p, s);
  CHECK(f.status_name == "Solve_Succeeded");
  CHECK((f.x - Eigen::Vector2d(1, 1)).norm() < 1e-5);
}

TEST_CASE("liao_ipopt_problem_reports_an_infeasible_problem", "[liao][ipopt]") {
  // x0 + x1 = 5 with 0 <= x <= 1: no feasible point
  IpoptProblem p;
  p.x_lower = Eigen::Vector2d(0, 0);
  p.x_upper = Eigen::Vector2d(1, 1);
  p.x0 = Eigen::Vector2d(0.5, 0.5);
  p.g_lower = p.g_upper = Eigen::VectorXd::Constant(1, 5.0);
  p.f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  p.grad_f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(2 * x); };
  p.g = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x.sum()); };
  p.jac_g = [](const Eigen::VectorXd&) { return Eigen::MatrixXd::Ones(1, 2); };
  const IpoptOutcome o = solve_with_ipopt(p);
  INFO(o.status_name);
  CHECK(o.status_name == "Infeasible_Problem_Detected");
  CHECK_FALSE(o.success);
  CHECK(o.max_constraint_violation > 2.9);  // at best x = (1, 1): 5 - 2 = 3
  // inconsistent sizes are a programming error, not an Ipopt status
  IpoptProblem bad = p;
  bad.x_upper = Eigen::Vector3d(1, 1, 1);
  CHECK_THROWS_AS(solve_with_ipopt(bad), std::invalid_argument);
  CHECK(ipopt_status_name(12345) == "Ipopt_status_12345");
}

TEST_CASE("liao_ipopt_problem_dense_and_mumps_linear_solvers_agree", "[liao][ipopt][dense_ma27]") {
  // The same problems through Ipopt's MA27 interface with fesarm's dense
  // solver and through MUMPS (this binary links both, and Simbody): a
  // successful dense run means Ipopt called fesarm's MA27 routines (there is
  // no other MA27 in the process: Ipopt would throw "not available").
  IpoptLinearSolver parsed = IpoptLinearSolver::mumps;
  CHECK(parse_ipopt_linear_solver("dense", parsed));
  CHECK(parsed == IpoptLinearSolver::dense);
  CHECK_FALSE(parse_ipopt_linear_solver("ma27", parsed));
  CHECK(IpoptSettings{}.linear_solver == IpoptLinearSolver::dense);  // the default
  IpoptProblem dependent = qp();
  // the equality twice: a rank-deficient Jacobian, a singular KKT matrix
  // until Ipopt perturbs it (the dense solver's INFO(1) = 3 path)
  dependent.g_lower = Eigen::Vector3d(6, 1, 1);
  dependent.g_upper = Eigen::Vector3d(1e20, 1, 1);
  dependent.g = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(Eigen::Vector3d(x.sum(), x(0) - x(1), x(0) - x(1))); };
  dependent.jac_g = [](const Eigen::VectorXd&) {
    Eigen::MatrixXd J(3, 3);
    J << 1, 1, 1, 1, -1, 0, 1, -1, 0;
    return J;
  };
  for (const IpoptProblem& p : {qp(), dependent}) {
    IpoptSettings s;
    s.linear_solver = IpoptLinearSolver::mumps;
    const IpoptOutcome m = solve_with_ipopt(p, s);
    s.linear_solver = IpoptLinearSolver::dense;
    const IpoptOutcome d = solve_with_ipopt(p, s);
    INFO(m.status_name << " / " << d.status_name);
    CHECK(m.linear_solver == "mumps");
    CHECK(d.linear_solver == "dense");
    // Ipopt's clock calls reach fesarm's (optimisation/ipopt_clock.h), coarse by default
    CHECK(d.clock == "coarse");
    CHECK(ipopt_clock_is_fesarms());
    REQUIRE(m.success);
    REQUIRE(d.success);
    CHECK((d.x - Eigen::Vector3d(3.2, 2.2, 0.6)).norm() < 1e-6);
    CHECK((d.x - m.x).norm() < 1e-8);
    CHECK(std::abs(d.objective - m.objective) < 1e-7);  // both within Ipopt's tol 1e-8 of the optimum
  }
}

TEST_CASE("liao_ipopt_clock_coarse_and_exact_readings", "[liao][ipopt]") {
  // exact: a getrusage per reading; coarse: one reading serves for up to
  // 100 us of monotonic time, so a burst of readings costs one system call;
  // both never run backwards
  {
    const ScopedIpoptClock exact(IpoptClock::exact);
    const long long before = ipopt_clock_readings();
    double last = Ipopt::CpuTime();
    for (int i = 0; i < 100; ++i) {
      const double t = Ipopt::CpuTime();
      CHECK(t >= last);
      last = t;
    }
    CHECK(ipopt_clock_readings() - before == 101);
  }
  const ScopedIpoptClock coarse(IpoptClock::coarse);
  const long long before = ipopt_clock_readings();
  for (int i = 0; i < 100; ++i) (void)Ipopt::SysTime();
  CHECK(ipopt_clock_readings() - before <= 10);  // 100 calls take a few us: one reading (more only if preempted)
  CHECK(ipopt_clock_readings() - before >= 1);
  // the reading is refreshed after the period
  const double t0 = Ipopt::CpuTime();
  volatile double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(20)) sink = sink + 1.0;
  CHECK(Ipopt::CpuTime() > t0);  // 20 ms of busy work, visible to the coarse clock
}

TEST_CASE("liao_ipopt_problem_dense_solves_run_concurrently_with_serial_results", "[liao][ipopt][dense_ma27]") {
  // Dense solves are not serialised: four threads, each many solves of the
  // QP and of Rosenbrock with its equality, every result bit-identical to
  // the serial one (iterations, x, objective).
  IpoptProblem rosen;
  rosen.x_lower = Eigen::Vector2d(-5, -5);
  rosen.x_upper = Eigen::Vector2d(5, 5);
  rosen.x0 = Eigen::Vector2d(-1.2, 1.0);
  rosen.g_lower = rosen.g_upper = Eigen::VectorXd::Constant(1, 1.5);  // x0 + x1 = 1.5
  rosen.f = [](const Eigen::VectorXd& x) { return 100 * std::pow(x(1) - x(0) * x(0), 2) + std::pow(1 - x(0), 2); };
  rosen.grad_f = [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(Eigen::Vector2d(-400 * x(0) * (x(1) - x(0) * x(0)) - 2 * (1 - x(0)),
                                           200 * (x(1) - x(0) * x(0))));
  };
  rosen.g = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x.sum()); };
  rosen.jac_g = [](const Eigen::VectorXd&) { return Eigen::MatrixXd::Ones(1, 2); };
  const std::vector<IpoptProblem> problems{qp(), rosen};
  std::vector<IpoptOutcome> serial;
  for (const IpoptProblem& p : problems) serial.push_back(solve_with_ipopt(p));
  for (const IpoptOutcome& o : serial) REQUIRE(o.success);
  constexpr int kThreads = 4, kSolves = 25;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < kSolves; ++k) {
        const std::size_t i = static_cast<std::size_t>((t + k) % 2);
        const IpoptOutcome o = solve_with_ipopt(problems[i]);
        if (o.status != serial[i].status || o.iterations != serial[i].iterations || o.x != serial[i].x ||
            o.objective != serial[i].objective)
          ++mismatches[static_cast<std::size_t>(t)];
      }
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) CHECK(mismatches[static_cast<std::size_t>(t)] == 0);
}
