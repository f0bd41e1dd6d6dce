#pragma once
// A small dense wrapper around Ipopt (3.11): the problem is given as
// callbacks, the Hessian is approximated by limited-memory BFGS, and the
// outcome carries Ipopt's own return status so that failures are reported,
// never mistaken for results. Thread-safe: solves with MUMPS (not
// reentrant) are serialised process-wide, solves with the dense solver run
// concurrently.
// Linear solver of the KKT systems: `dense` (default) is fesarm's own
// Bunch-Kaufman LDL^T (optimisation/dense_ma27.h) handed to Ipopt's MA27
// interface; `mumps` is the MUMPS that Debian's Ipopt is built with.
//   minimise f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u
#include <functional>
#include <string>

#include <Eigen/Core>

namespace fesarm {

struct IpoptProblem {
  Eigen::VectorXd x_lower, x_upper, g_lower, g_upper, x0;
  std::function<double(const Eigen::VectorXd&)> f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> grad_f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> g;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd&)> jac_g;  // m x n dense
};

enum class IpoptLinearSolver { dense, mumps };

// "dense" / "mumps"; parse: false for another name.
std::string ipopt_linear_solver_name(IpoptLinearSolver s);
bool parse_ipopt_linear_solver(const std::string& name, IpoptLinearSolver& out);

struct IpoptSettings {
  double tol = 1e-8;
  double constr_viol_tol = 1e-8;
  int max_iter = 500;
  int print_level = 0;
  double max_cpu_time_s = 60.0;
  IpoptLinearSolver linear_solver = IpoptLinearSolver::dense;
};

struct IpoptOutcome {
  int status = -999;            // Ipopt::ApplicationReturnStatus
  std::string status_name;      // e.g. "Solve_Succeeded", "Infeasible_Problem_Detected"
  bool success = false;         // Solve_Succeeded or Solved_To_Acceptable_Level
  Eigen::VectorXd x, g;
  double objective = 0;
  int iterations = 0;
  double max_constraint_violation = 0;
  std::string linear_solver;    // the one that ran: "dense" or "mumps"
  std::string clock;            // Ipopt's CPU-time clock: "coarse" / "exact" (fesarm's) or "ipopt" (optimisation/ipopt_clock.h)
};

IpoptOutcome solve_with_ipopt(const IpoptProblem& problem, const IpoptSettings& settings = {});

std::string ipopt_status_name(int status);

}  // namespace fesarm
