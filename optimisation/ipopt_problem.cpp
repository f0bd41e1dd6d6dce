#include "optimisation/ipopt_problem.h"
#include "optimisation/dense_ma27.h"
#include "optimisation/ipopt_clock.h"

#include <algorithm>
#include <mutex>
#include <cmath>
#include <stdexcept>

#include <dlfcn.h>

#include <coin/HSLLoader.h>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpTNLP.hpp>

namespace fesarm {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class DenseTnlp : public Ipopt::TNLP {
 public:
  explicit DenseTnlp(const IpoptProblem& p) : p_(p) {}
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.x0.size());
    m = static_cast<Index>(p_.g_lower.size());
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) { xl[i] = p_.x_lower(i); xu[i] = p_.x_upper(i); }
    for (Index j = 0; j < m; ++j) { gl[j] = p_.g_lower(j); gu[j] = p_.g_upper(j); }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) for (Index i = 0; i < n; ++i) x[i] = p_.x0(i);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = p_.f(map(n, x));
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* gf) override {
    const Eigen::VectorXd g = p_.grad_f(map(n, x));
    std::copy(g.data(), g.data() + n, gf);
    return g.allFinite();
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::VectorXd v = p_.g(map(n, x));
    if (v.size() != m) return false;
    std::copy(v.data(), v.data() + m, g);
    return v.allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index r = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c, ++k) { iRow[k] = r; jCol[k] = c; }
      return true;
    }
    const Eigen::MatrixXd Jg = p_.jac_g(map(n, x));
    Index k = 0;
    for (Index r = 0; r < m; ++r)
      for (Index c = 0; c < n; ++c, ++k) values[k] = Jg(r, c);
    return Jg.allFinite();
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number* g, const Number*, Number obj, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.x = map(n, x);
    out_.g = Eigen::Map<const Eigen::VectorXd>(g, m);
    out_.objective = obj;
    out_.iterations = ip_data ? static_cast<int>(ip_data->iter_count()) : 0;
  }
  IpoptOutcome out_;

 private:
  static Eigen::VectorXd map(Index n, const Number* x) { return Eigen::Map<const Eigen::VectorXd>(x, n); }
  const IpoptProblem& p_;
};

// Hands fesarm's dense solver to Ipopt's MA27 interface (once per process;
// Ipopt keeps the four pointers in its linear-solver loader, which then never
// dlopen()s an HSL library) and checks that the MA27 entry points Ipopt's
// interface calls are that loader's own forwarding functions: a real HSL
// library linked into the process would take precedence over them by symbol
// interposition, and is refused here rather than silently used.
void install_dense_ma27() {
  static std::once_flag once;
  static std::string error;  // guards the library's registry: written once, under the once_flag
  std::call_once(once, [] {
    LSL_setMA27(fesarm_dense_ma27ad, fesarm_dense_ma27bd, fesarm_dense_ma27cd, fesarm_dense_ma27id);
    Dl_info loader{}, callee{};
    void* const ma27bd = dlsym(RTLD_DEFAULT, "ma27bd_");
    if (!LSL_isMA27available())
      error = "Ipopt's linear-solver loader did not accept the dense solver (LSL_isMA27available() is false)";
    else if (!ma27bd || !dladdr(reinterpret_cast<void*>(&LSL_setMA27), &loader) || !dladdr(ma27bd, &callee) ||
             loader.dli_fbase != callee.dli_fbase)
      error = std::string("ipopt.linear_solver = \"dense\": the MA27 routine ma27bd_ that Ipopt calls is defined in ") +
              (ma27bd && callee.dli_fname ? callee.dli_fname : "no loaded library") +
              ", not in Ipopt's own loader (" + (loader.dli_fname ? loader.dli_fname : "?") +
              "): another MA27 would run; use ipopt.linear_solver = \"mumps\" or unlink that library";
  });
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace

std::string ipopt_linear_solver_name(IpoptLinearSolver s) {
  return s == IpoptLinearSolver::dense ? "dense" : "mumps";
}

bool parse_ipopt_linear_solver(const std::string& name, IpoptLinearSolver& out) {
  if (name == "dense") out = IpoptLinearSolver::dense;
  else if (name == "mumps") out = IpoptLinearSolver::mumps;
  else return false;
  return true;
}

std::string ipopt_status_name(int s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "Ipopt_status_" + std::to_string(s);
  }
}

IpoptOutcome solve_with_ipopt(const IpoptProblem& problem, const IpoptSettings& settings) {
  const auto n = problem.x0.size();
  if (problem.x_lower.size() != n || problem.x_upper.size() != n || problem.g_lower.size() != problem.g_upper.size())
    throw std::invalid_argument("ipopt_problem: inconsistent sizes");
  // MUMPS is not thread-safe (concurrent solves abort in DMUMPS_LOAD_INIT):
  // its solves are serialised process-wide. This is the one piece of shared
  // state, and it guards a library's. Solves with the dense solver run
  // concurrently: it keeps no state outside the arrays of its caller, and
  // Ipopt 3.11.9 itself keeps none between application objects (its one
  // mutable static, TaggedObject::unique_tag_, is thread-local: .tdata in
  // Debian's libipopt.so.1; the rest of .bss is the loader's MA27 pointers,
  // written once under install_dense_ma27's once_flag, MA28 common blocks
  // (not used) and MUMPS' instance count); docs/liao_stability.md.
  const bool dense = settings.linear_solver == IpoptLinearSolver::dense;
  if (dense) install_dense_ma27();
  static std::mutex mumps_mutex;
  std::unique_lock<std::mutex> lock(mumps_mutex, std::defer_lock);
  if (!dense) lock.lock();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", settings.tol);
  app->Options()->SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
  app->Options()->SetIntegerValue("max_iter", settings.max_iter);
  app->Options()->SetIntegerValue("print_level", settings.print_level);
  app->Options()->SetNumericValue("max_cpu_time", settings.max_cpu_time_s);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("sb", "yes");  // no banner
  if (dense) {
    app->Options()->SetStringValue("linear_solver", "ma27");            // its interface, fesarm's solver
    app->Options()->SetStringValue("linear_system_scaling", "none");    // MC19 is HSL's; the solver scales itself
    app->Options()->SetStringValue("ma27_ignore_singularity", "no");    // singular -> Ipopt's perturbation
  } else {
    app->Options()->SetStringValue("linear_solver", "mumps");
  }
  IpoptOutcome out;
  out.linear_solver = ipopt_linear_solver_name(settings.linear_solver);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = Ipopt::Invalid_Option;
    out.status_name = ipopt_status_name(out.status);
    return out;
  }
  Ipopt::SmartPtr<DenseTnlp> nlp = new DenseTnlp(problem);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  out = nlp->out_;
  out.linear_solver = ipopt_linear_solver_name(settings.linear_solver);
  out.clock = ipopt_clock_name();
  out.status = static_cast<int>(st);
  out.status_name = ipopt_status_name(out.status);
  out.success = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  if (out.g.size() == problem.g_lower.size())
    for (int j = 0; j < out.g.size(); ++j)
      out.max_constraint_violation = std::max({out.max_constraint_violation, problem.g_lower(j) - out.g(j),
                                               out.g(j) - problem.g_upper(j)});
  return out;
}

}  // namespace fesarm
