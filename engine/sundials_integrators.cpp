// CVODE (BDF, Newton, dense direct solver with difference-quotient Jacobian)
// and IDA (the same on the implicit residual). SUNDIALS 6 API. The dense
// solver is fesarm's (engine/dense_lu_solver.h) unless the settings ask for
// SUNDIALS' own; the two give identical results.
//
// Link-order note: this file must resolve N_V*/SUN* to SUNDIALS 6, not to
// the old copies inside Simbody's libSimTKmath (see cmake/Dependencies.cmake).
#include "engine/sundials_integrators.h"

#include "engine/bordered_lu_solver.h"
#include "engine/dense_lu_solver.h"
#include "engine/fixed_size_vector_ops.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <cvode/cvode_proj.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace fesarm {
namespace {

// RAII owners of the SUNDIALS objects.
struct Sundials {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector yp = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  Sundials(int n, bool with_yp, const std::string& linear_solver, bool fixed_size_vectors,
           const std::vector<std::pair<int, int>>& blocks = {}) {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    y = N_VNew_Serial(n, ctx);
    if (with_yp) yp = N_VNew_Serial(n, ctx);
    if (fixed_size_vectors) {  // CVODE's and IDA's internal vectors are clones of these
      use_fixed_size_vector_ops(y);
      if (yp) use_fixed_size_vector_ops(yp);
    }
    A = SUNDenseMatrix(n, n, ctx);
    if (linear_solver == "sundials_dense")
      LS = SUNLinSol_Dense(y, A, ctx);
    else if (!blocks.empty() && (LS = make_bordered_lu_solver(y, A, ctx, blocks)) != nullptr)
      ;  // block elimination
    else
      LS = make_dense_lu_solver(y, A, ctx);
    if (!y || !A || !LS || (with_yp && !yp)) throw std::runtime_error("SUNDIALS allocation failed");
  }
  ~Sundials() {
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (yp) N_VDestroy(yp);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
};

// Shared callback glue: calls the problem, converts exceptions and
// non-finite outputs into SUNDIALS return codes, remembers the first error.
struct Callback {
  OdeProblem* problem = nullptr;
  std::exception_ptr error;
  int n = 0;
  long non_finite = 0;             // right-hand sides that returned NaN/Inf
  double first_non_finite_t = 0.0;
  std::string last_solver_message;  // SUNDIALS' own text (not printed)
  // The problem's own Jacobian (CVODE's linear-system function, below).
  void* cvode_mem = nullptr;
  std::vector<double> jacobian;    // saved J, n x n column-major, reused while CVODE allows
  std::vector<double> increment;   // difference-quotient increments of y
  long jacobian_evaluations = 0;
  long jacobian_rhs_calls = 0;     // right-hand sides the problem evaluated for its Jacobians
  int finish(double t, int flag, const double* out) {
    if (flag != 0) return flag;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(out[i])) {
        if (non_finite++ == 0) first_non_finite_t = t;
        return 1;  // recoverable: retry with a smaller step
      }
    return 0;
  }
  std::string details() const {
    std::string d;
    if (!last_solver_message.empty()) d += "; solver says: " + last_solver_message;
    if (non_finite > 0)
      d += "; the right-hand side returned non-finite values " + std::to_string(non_finite) +
           " times, first at t = " + std::to_string(first_non_finite_t) + " s";
    return d;
  }
};

// SUNDIALS error handler: keep the message for the exception instead of
// printing it to stderr.
void keep_message(int, const char*, const char*, char* msg, void* user) {
  static_cast<Callback*>(user)->last_solver_message = msg ? msg : "";
}

// flag_name is malloc'ed by SUNDIALS' Get*ReturnFlagName; freed here.
std::string sundials_message(const char* method, const char* what, int flag, double t,
                             char* flag_name) {
  std::ostringstream msg;
  msg << method << " failed at t = " << t << " s: " << what << " ("
      << (flag_name ? flag_name : "?") << ", flag " << flag << ")";
  std::free(flag_name);
  return msg.str();
}

// With the problem's own (cheap) Jacobian, unless the settings say otherwise:
// at most 8 steps between Jacobians and 10 between Newton matrices (CVODE:
// 51 and 20); fresher matrices mean fewer Newton iterations and steps
// (bench_jagodnik_cost, bench/RESULTS.md).
constexpr long kOwnJacobianMsbj = 8;
constexpr long kOwnJacobianMsbp = 10;

// The problem's Jacobian blocks when its own Jacobian and block elimination are used.
std::vector<std::pair<int, int>> block_structure(const IntegratorSettings& s, const OdeProblem& p) {
  if (s.linear_solver != "bordered_lu" || s.jacobian != "problem" || !p.has_jacobian()) return {};
  return p.jacobian_blocks();
}

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const IntegratorSettings& s, OdeProblem& p)
      : settings_(s), n_(p.size()), sun_(n_, false, s.linear_solver, s.fixed_size_vectors, block_structure(s, p)) {
    cb_.problem = &p;
    cb_.n = n_;
  }
  ~CvodeIntegrator() override {
    if (mem_) CVodeFree(&mem_);
  }

  void initialize(double t0, const double* y0) override {
    if (mem_) CVodeFree(&mem_);
    double* y = N_VGetArrayPointer(sun_.y);
    for (int i = 0; i < n_; ++i) y[i] = y0[i];
    mem_ = CVodeCreate(CV_BDF, sun_.ctx);
    if (!mem_) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(mem_, &CvodeIntegrator::f, t0, sun_.y), "CVodeInit");
    check(CVodeSetUserData(mem_, &cb_), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(mem_, keep_message, &cb_), "CVodeSetErrHandlerFn");
    check(CVodeSStolerances(mem_, settings_.relative_tolerance, settings_.absolute_tolerance),
          "CVodeSStolerances");
    check(CVodeSetLinearSolver(mem_, sun_.LS, sun_.A), "CVodeSetLinearSolver");
    cb_.cvode_mem = mem_;
    cb_.jacobian_evaluations = cb_.jacobian_rhs_calls = 0;
    const bool own_jacobian = settings_.jacobian == "problem" && cb_.problem->has_jacobian();
    if (own_jacobian) {
      cb_.jacobian.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0);
      cb_.increment.assign(static_cast<std::size_t>(n_), 0.0);
      check(CVodeSetLinSysFn(mem_, &CvodeIntegrator::linear_system), "CVodeSetLinSysFn");
    }
    const long msbj = settings_.max_steps_between_jacobians > 0 ? settings_.max_steps_between_jacobians
                                                                : (own_jacobian ? kOwnJacobianMsbj : 0);
    if (msbj > 0) check(CVodeSetJacEvalFrequency(mem_, msbj), "CVodeSetJacEvalFrequency");
    const long msbp = settings_.linear_setup_frequency > 0 ? settings_.linear_setup_frequency
                                                           : (own_jacobian ? kOwnJacobianMsbp : 0);
    if (msbp > 0) check(CVodeSetLSetupFrequency(mem_, msbp), "CVodeSetLSetupFrequency");
    if (settings_.delta_gamma_max > 0.0)
      check(CVodeSetDeltaGammaMaxLSetup(mem_, settings_.delta_gamma_max), "CVodeSetDeltaGammaMaxLSetup");
    check(CVodeSetMaxNumSteps(mem_, settings_.max_steps_per_output), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxOrd(mem_, settings_.max_order), "CVodeSetMaxOrd");
    if (settings_.max_step_s > 0.0) check(CVodeSetMaxStep(mem_, settings_.max_step_s), "CVodeSetMaxStep");
    if (cb_.problem->has_projection()) check(CVodeSetProjFn(mem_, &CvodeIntegrator::proj), "CVodeSetProjFn");
    t_ = t0;
    num_events_ = cb_.problem->num_events();
    events_ = 0;
    before_restarts_ = IntegratorStats{};
    if (num_events_ > 0) {
      cb_.problem->begin_events(t0, y);
      roots_.assign(static_cast<std::size_t>(num_events_), 0);
      check(CVodeRootInit(mem_, num_events_, &CvodeIntegrator::g), "CVodeRootInit");
      std::vector<int> decreasing(static_cast<std::size_t>(num_events_), -1);
      check(CVodeSetRootDirection(mem_, decreasing.data()), "CVodeSetRootDirection");
    }
  }

  void advance(double t_out, double* y_out) override {
    while (t_out > t_) {
      if (settings_.stop_at_outputs) check(CVodeSetStopTime(mem_, t_out), "CVodeSetStopTime");
      const int flag = CVode(mem_, t_out, sun_.y, &t_, CV_NORMAL);
      if (cb_.error) std::rethrow_exception(cb_.error);
      if (flag < 0)
        throw IntegrationError(sundials_message("CVODE", "cannot advance", flag, t_,
                                                CVodeGetReturnFlagName(flag)) + cb_.details(),
                               t_);
      if (flag != CV_ROOT_RETURN) break;
      // An event: let the problem switch its modes, then restart the
      // multistep method from the (possibly changed) state at t_.
      check(CVodeGetRootInfo(mem_, roots_.data()), "CVodeGetRootInfo");
      if (++events_ > settings_.max_events) {
        std::ostringstream msg;
        msg << "CVODE: more than " << settings_.max_events << " events by t = " << t_
            << " s (chattering switches; raise integrator max_events or check the event functions)";
        throw IntegrationError(msg.str(), t_);
      }
      cb_.problem->on_events(t_, N_VGetArrayPointer(sun_.y), roots_.data());
      before_restarts_ = stats();  // CVodeReInit resets the counters
      cb_.jacobian_evaluations = cb_.jacobian_rhs_calls = 0;
      check(CVodeReInit(mem_, t_, sun_.y), "CVodeReInit");
    }
    const double* y = N_VGetArrayPointer(sun_.y);
    for (int i = 0; i < n_; ++i) y_out[i] = y[i];
  }

  IntegratorStats stats() const override {
    IntegratorStats st;
    long v = 0;
    CVodeGetNumSteps(mem_, &v); st.steps = before_restarts_.steps + v;
    long rhs = 0, lin_rhs = 0, g_evals = 0;
    CVodeGetNumRhsEvals(mem_, &rhs);
    CVodeGetNumLinRhsEvals(mem_, &lin_rhs);
    if (num_events_ > 0) CVodeGetNumGEvals(mem_, &g_evals);  // each g evaluates the rhs once
    st.rhs_evaluations =
        before_restarts_.rhs_evaluations + rhs + lin_rhs + g_evals + cb_.jacobian_rhs_calls;
    CVodeGetNumJacEvals(mem_, &v);  // also counts the problem's Jacobians
    st.jacobian_evaluations = before_restarts_.jacobian_evaluations + v;
    CVodeGetNumNonlinSolvIters(mem_, &v); st.newton_iterations = before_restarts_.newton_iterations + v;
    CVodeGetNumLinSolvSetups(mem_, &v); st.linear_setups = before_restarts_.linear_setups + v;
    CVodeGetNumErrTestFails(mem_, &v); st.error_test_failures = before_restarts_.error_test_failures + v;
    CVodeGetNumNonlinSolvConvFails(mem_, &v);
    st.nonlinear_convergence_failures = before_restarts_.nonlinear_convergence_failures + v;
    st.events = events_;
    return st;
  }

 private:
  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* cb = static_cast<Callback*>(user);
    try {
      double* out = N_VGetArrayPointer(ydot);
      return cb->finish(t, cb->problem->rhs(t, N_VGetArrayPointer(y), out), out);
    } catch (...) {
      if (!cb->error) cb->error = std::current_exception();
      return -1;
    }
  }
  // CVODE's linear-system function: A = I - gamma J with the problem's J,
  // re-evaluated when CVODE asks (!jok), else the saved one. The same
  // arithmetic as CVODE's own (SUNMatCopy, then SUNMatScaleAddI(-gamma)).
  static int linear_system(realtype t, N_Vector y, N_Vector fy, SUNMatrix A, booleantype jok,
                           booleantype* jcur, realtype gamma, void* user, N_Vector ewt, N_Vector,
                           N_Vector) {
    auto* cb = static_cast<Callback*>(user);
    const int n = cb->n;
    double* J = cb->jacobian.data();
    if (!jok) {
      // CVODE's difference-quotient increments (cvLsDenseDQJac):
      // max(sqrt(uround) |y_j|, minInc / w_j), minInc = 1000 |h| uround n ||fy||_wrms.
      if (CVodeGetErrWeights(cb->cvode_mem, ewt) < 0) return -1;
      double h = 0.0;
      CVodeGetCurrentStep(cb->cvode_mem, &h);
      const double fnorm = N_VWrmsNorm(fy, ewt);
      const double min_inc = fnorm != 0.0 ? 1000.0 * std::fabs(h) * UNIT_ROUNDOFF * n * fnorm : 1.0;
      const double srur = std::sqrt(UNIT_ROUNDOFF);
      const double* yd = N_VGetArrayPointer(y);
      const double* w = N_VGetArrayPointer(ewt);
      for (int j = 0; j < n; ++j) cb->increment[j] = std::max(srur * std::fabs(yd[j]), min_inc / w[j]);
      long calls = 0;
      int flag = 0;
      try {
        flag = cb->problem->jacobian(t, yd, N_VGetArrayPointer(fy), cb->increment.data(), J, &calls);
      } catch (...) {
        if (!cb->error) cb->error = std::current_exception();
        return -1;
      }
      ++cb->jacobian_evaluations;
      cb->jacobian_rhs_calls += calls;
      if (flag != 0) return flag;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    double* a = SUNDenseMatrix_Data(A);
    const int nn = n * n;
    for (int k = 0; k < nn; ++k) a[k] = -gamma * J[k];
    for (int j = 0; j < n; ++j) a[j * n + j] += 1.0;
    return 0;
  }
  static int proj(realtype t, N_Vector y, N_Vector corr, realtype, N_Vector err, void* user) {
    auto* cb = static_cast<Callback*>(user);
    try {
      double* out = N_VGetArrayPointer(corr);
      return cb->finish(t, cb->problem->project(t, N_VGetArrayPointer(y), out, err ? N_VGetArrayPointer(err) : nullptr), out);
    } catch (...) {
      if (!cb->error) cb->error = std::current_exception();
      return -1;
    }
  }
  static int g(realtype t, N_Vector y, realtype* gout, void* user) {
    auto* cb = static_cast<Callback*>(user);
    try {
      cb->problem->event_functions(t, N_VGetArrayPointer(y), gout);
      return 0;
    } catch (...) {
      if (!cb->error) cb->error = std::current_exception();
      return -1;
    }
  }
  void check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("CVODE set-up: ") + what + " failed");
  }

  IntegratorSettings settings_;
  int n_;
  Sundials sun_;
  Callback cb_;
  void* mem_ = nullptr;
  double t_ = 0.0;
  int num_events_ = 0;
  long events_ = 0;
  std::vector<int> roots_;
  IntegratorStats before_restarts_;  // counters accumulated before the last CVodeReInit
};

class IdaIntegrator final : public Integrator {
 public:
  IdaIntegrator(const IntegratorSettings& s, OdeProblem& p)
      : settings_(s), n_(p.size()), sun_(n_, true, s.linear_solver, s.fixed_size_vectors) {
    cb_.problem = &p;
    cb_.n = n_;
  }
  ~IdaIntegrator() override {
    if (mem_) IDAFree(&mem_);
  }

  void initialize(double t0, const double* y0) override {
    if (mem_) IDAFree(&mem_);
    double* y = N_VGetArrayPointer(sun_.y);
    double* yp = N_VGetArrayPointer(sun_.yp);
    for (int i = 0; i < n_; ++i) y[i] = y0[i];
    // Consistent initial derivative from the explicit form.
    const int flag = cb_.problem->rhs(t0, y, yp);
    if (flag != 0) throw IntegrationError("IDA: right-hand side failed at the initial state", t0);
    mem_ = IDACreate(sun_.ctx);
    if (!mem_) throw std::runtime_error("IDACreate failed");
    check(IDAInit(mem_, &IdaIntegrator::res, t0, sun_.y, sun_.yp), "IDAInit");
    check(IDASetUserData(mem_, &cb_), "IDASetUserData");
    check(IDASetErrHandlerFn(mem_, keep_message, &cb_), "IDASetErrHandlerFn");
    check(IDASStolerances(mem_, settings_.relative_tolerance, settings_.absolute_tolerance),
          "IDASStolerances");
    check(IDASetLinearSolver(mem_, sun_.LS, sun_.A), "IDASetLinearSolver");
    check(IDASetMaxNumSteps(mem_, settings_.max_steps_per_output), "IDASetMaxNumSteps");
    check(IDASetMaxOrd(mem_, settings_.max_order), "IDASetMaxOrd");
    if (settings_.max_step_s > 0.0) check(IDASetMaxStep(mem_, settings_.max_step_s), "IDASetMaxStep");
    t_ = t0;
  }

  void advance(double t_out, double* y_out) override {
    if (t_out > t_) {
      const int flag = IDASolve(mem_, t_out, &t_, sun_.y, sun_.yp, IDA_NORMAL);
      if (cb_.error) std::rethrow_exception(cb_.error);
      if (flag < 0)
        throw IntegrationError(sundials_message("IDA", "cannot advance", flag, t_,
                                                IDAGetReturnFlagName(flag)) + cb_.details(),
                               t_);
    }
    const double* y = N_VGetArrayPointer(sun_.y);
    for (int i = 0; i < n_; ++i) y_out[i] = y[i];
  }

  IntegratorStats stats() const override {
    IntegratorStats st;
    long v = 0;
    IDAGetNumSteps(mem_, &v); st.steps = v;
    long res = 0, lin_res = 0;
    IDAGetNumResEvals(mem_, &res);
    IDAGetNumLinResEvals(mem_, &lin_res);
    st.rhs_evaluations = res + lin_res;
    IDAGetNumJacEvals(mem_, &v); st.jacobian_evaluations = v;
    IDAGetNumErrTestFails(mem_, &v); st.error_test_failures = v;
    IDAGetNumNonlinSolvConvFails(mem_, &v); st.nonlinear_convergence_failures = v;
    return st;
  }

 private:
  static int res(realtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
    auto* cb = static_cast<Callback*>(user);
    try {
      double* out = N_VGetArrayPointer(r);
      return cb->finish(
          t, cb->problem->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), out), out);
    } catch (...) {
      if (!cb->error) cb->error = std::current_exception();
      return -1;
    }
  }
  void check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("IDA set-up: ") + what + " failed");
  }

  IntegratorSettings settings_;
  int n_;
  Sundials sun_;
  Callback cb_;
  void* mem_ = nullptr;
  double t_ = 0.0;
};

}  // namespace

std::unique_ptr<Integrator> make_cvode_integrator(const IntegratorSettings& s, OdeProblem& p) {
  return std::make_unique<CvodeIntegrator>(s, p);
}
std::unique_ptr<Integrator> make_ida_integrator(const IntegratorSettings& s, OdeProblem& p) {
  return std::make_unique<IdaIntegrator>(s, p);
}

}  // namespace fesarm
