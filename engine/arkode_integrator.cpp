// ARKODE ERKStep (SUNDIALS 6 API): adaptive explicit Runge-Kutta, by default
// Dormand-Prince 5(4) (ARKODE_DORMAND_PRINCE_7_4_5). A one-step method: it
// keeps no history across a step, so a right-hand side whose derivatives
// jump at known times (e.g. a controller input interpolated linearly between
// samples: a kink at every sample) costs nothing extra when each step ends
// at those times. With IntegratorSettings::stop_at_outputs every advance()
// stops exactly at t_out (ERKStepSetStopTime) and returns the step's own end
// state (no interpolation). Link-order note as in sundials_integrators.cpp.
#include "engine/arkode_integrator.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

namespace fesarm {
namespace {

struct ErkCallback {
  OdeProblem* problem = nullptr;
  std::exception_ptr error;
  int n = 0;
  long non_finite = 0;
  std::string last_solver_message;
};

void keep_message(int, const char*, const char*, char* msg, void* user) {
  static_cast<ErkCallback*>(user)->last_solver_message = msg ? msg : "";
}

class ErkIntegrator final : public Integrator {
 public:
  ErkIntegrator(const IntegratorSettings& s, OdeProblem& p) : settings_(s), n_(p.size()) {
    cb_.problem = &p;
    cb_.n = n_;
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(n_, ctx_);
    if (!y_) throw std::runtime_error("SUNDIALS allocation failed");
  }
  ~ErkIntegrator() override {
    if (mem_) ERKStepFree(&mem_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;

  void initialize(double t0, const double* y0) override {
    if (mem_) ERKStepFree(&mem_);
    double* y = N_VGetArrayPointer(y_);
    for (int i = 0; i < n_; ++i) y[i] = y0[i];
    mem_ = ERKStepCreate(&ErkIntegrator::f, t0, y_, ctx_);
    if (!mem_) throw std::runtime_error("ERKStepCreate failed");
    check(ERKStepSetUserData(mem_, &cb_), "ERKStepSetUserData");
    check(ERKStepSetErrHandlerFn(mem_, keep_message, &cb_), "ERKStepSetErrHandlerFn");
    check(ERKStepSStolerances(mem_, settings_.relative_tolerance, settings_.absolute_tolerance),
          "ERKStepSStolerances");
    check(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSetMaxNumSteps(mem_, settings_.max_steps_per_output), "ERKStepSetMaxNumSteps");
    if (settings_.max_step_s > 0.0) check(ERKStepSetMaxStep(mem_, settings_.max_step_s), "ERKStepSetMaxStep");
    t_ = t0_ = t0;
  }

  void advance(double t_out, double* y_out) override {
    if (t_out > t_) {
      if (settings_.stop_at_outputs) {
        // The right-hand side may have changed at the output time just
        // reached (ControllerInput::output_interval): restart from the state
        // so that the first stage is evaluated anew instead of reusing the
        // last one (Dormand-Prince is first-same-as-last); the step size is kept.
        if (t_ > t0_) check(ERKStepReset(mem_, t_, y_), "ERKStepReset");
        check(ERKStepSetStopTime(mem_, t_out), "ERKStepSetStopTime");
      }
      const int flag = ERKStepEvolve(mem_, t_out, y_, &t_, ARK_NORMAL);
      if (cb_.error) std::rethrow_exception(cb_.error);
      if (flag < 0) {
        char* name = ERKStepGetReturnFlagName(flag);
        std::ostringstream msg;
        msg << "ERK failed at t = " << t_ << " s: cannot advance (" << (name ? name : "?") << ", flag " << flag
            << ")";
        std::free(name);
        if (!cb_.last_solver_message.empty()) msg << "; solver says: " << cb_.last_solver_message;
        if (cb_.non_finite > 0)
          msg << "; the right-hand side returned non-finite values " << cb_.non_finite << " times";
        throw IntegrationError(msg.str(), t_);
      }
    }
    const double* y = N_VGetArrayPointer(y_);
    for (int i = 0; i < n_; ++i) y_out[i] = y[i];
  }

  IntegratorStats stats() const override {
    IntegratorStats st;
    long v = 0;
    ERKStepGetNumSteps(mem_, &v);
    st.steps = v;
    ERKStepGetNumRhsEvals(mem_, &v);
    st.rhs_evaluations = v;
    ERKStepGetNumErrTestFails(mem_, &v);
    st.error_test_failures = v;
    return st;
  }

 private:
  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* cb = static_cast<ErkCallback*>(user);
    try {
      double* out = N_VGetArrayPointer(ydot);
      const int flag = cb->problem->rhs(t, N_VGetArrayPointer(y), out);
      if (flag != 0) return flag;
      for (int i = 0; i < cb->n; ++i)
        if (!std::isfinite(out[i])) {
          ++cb->non_finite;
          return 1;  // recoverable: ERKStep retries with a smaller step
        }
      return 0;
    } catch (...) {
      if (!cb->error) cb->error = std::current_exception();
      return -1;
    }
  }
  void check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("ERK set-up: ") + what + " failed");
  }

  IntegratorSettings settings_;
  int n_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  ErkCallback cb_;
  void* mem_ = nullptr;
  double t_ = 0.0, t0_ = 0.0;
};

}  // namespace

std::unique_ptr<Integrator> make_erk_integrator(const IntegratorSettings& s, OdeProblem& p) {
  return std::make_unique<ErkIntegrator>(s, p);
}

}  // namespace fesarm
