// Freeman study (issue 26): thread-CPU time of one default ILC trial
// (configs/freeman_ilc.toml, trial 1: v = ϑf*, 12.5 s, samples every 10 ms)
// with the settings of each speed-up switched back one at a time.
// Variants, interleaved round by round:
//   before: CVODE BDF on the 3 mobilities [ϑu, α, θ], projected onto the
//           forearm constraint by Simbody (realize + projectQ/projectU)
//           after every step: the study before issue 26
//   cvode, coordinates: the same BDF on [ϑu, ϑf] (engine/
//           coordinate_arm_system.h): no projection
//   erk: ARKODE's explicit Dormand-Prince 5(4) (the arm is not stiff)
//   stop at outputs: every step ends on the 10-ms sample grid, where the
//           slope of the ILC input v jumps, and the controller is told the
//           interval (ControllerInput::output_interval): no kink inside a step
//   erk, coordinates, stop at outputs = the default now (configs/freeman_ilc.toml)
//   no max step / rtol 1e-8, 1e-9: the default without integrator.max_step_s,
//           and at tighter tolerances
// Accuracy: the largest |Δϑu|, |Δϑf| over the 1251 samples and the change of
// the trial's RMS hand error against a reference run (CVODE on the
// coordinates, rtol 1e-10, atol 1e-12).
// Run: build/bench/bench_freeman_trial [rounds]   (default 5)
//      build/bench/bench_freeman_trial stiffness  (eigenvalues of the
//      coordinate system's Jacobian at every sample of the default trial)
//      build/bench/bench_freeman_trial profile  (default trials for 3 s, for perf record)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "bench/bench_clock.h"
#include "engine/controller_chain.h"
#include "engine/coordinate_arm_system.h"
#include "studies/freeman_ilc/engine_trial.h"
#include "studies/freeman_ilc/freeman_study.h"
#include "studies/freeman_ilc/ilc_trial.h"

using namespace fesarm;

namespace {

struct Variant {
  const char* name;
  std::string method;
  bool step_coordinates;
  bool stop_at_outputs;
  double max_step_s;  // < 0: the config's
  double rtol = 0;    // 0: the config's (atol = rtol / 100)
};

// The largest |λ| and the most negative Re λ of df/dy (central differences)
// of the arm in coordinates at every sample of the trial: the explicit
// method's step is stable while h |λ| stays inside its region (about 3.3 for
// Dormand-Prince on the negative real axis).
class StiffnessProbe final : public SampleObserver {
 public:
  explicit StiffnessProbe(CoordinateArmSystem& cs) : cs_(cs) {}
  void on_sample(double t, const ArmSystem&, const double* y_arm) override {
    const int n = cs_.size();
    std::vector<double> y(n), yp(n), fp(n), fm(n);
    cs_.from_mobilities(t, y_arm, y.data());
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
      yp = y;
      yp[j] += h;
      cs_.rhs(t, yp.data(), fp.data());
      yp[j] -= 2 * h;
      cs_.rhs(t, yp.data(), fm.data());
      for (int i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2 * h);
    }
    const Eigen::VectorXcd ev = J.eigenvalues();
    for (int i = 0; i < n; ++i) {
      max_abs = std::max(max_abs, std::abs(ev[i]));
      min_re = std::min(min_re, ev[i].real());
    }
  }
  double max_abs = 0.0, min_re = 0.0;

 private:
  CoordinateArmSystem& cs_;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const Config config = Config::from_file(std::string(FESARM_SOURCE_DIR) + "/configs/freeman_ilc.toml");
  const FreemanStudy base = read_freeman_study(config);
  if (argc > 1 && std::string(argv[1]) == "stiffness") {
    const FreemanContext ctx(base);
    const Eigen::VectorXd v = ctx.reference.q.col(1).head(ctx.reference.N);
    const LinearisingPD fes = make_trial_feedback(ctx, v);
    const FreemanJointFriction friction(base.shoulder_friction, base.elbow_friction);
    const ControllerChain chain({&fes, &ctx.robot, &friction});  // the trial's chain ("psi" robot: stateless)
    ArmSystem arm(*ctx.model, chain);
    CoordinateArmSystem cs(arm);
    StiffnessProbe probe(cs);
    run_trial(ctx, v, 0, {}, &probe);
    std::printf("default trial 1, Jacobian of the coordinate system at the 1251 samples: max |lambda| = %.1f 1/s, "
                "most negative Re lambda = %.1f 1/s; h |lambda| at h = Ts = 10 ms: %.2f\n",
                probe.max_abs, probe.min_re, 0.01 * probe.max_abs);
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "profile") {
    const FreemanContext ctx(base);
    const Eigen::VectorXd v = ctx.reference.q.col(1).head(ctx.reference.N);
    const double t0 = bench::thread_cpu_s();
    while (bench::thread_cpu_s() - t0 < 3.0) run_trial(ctx, v, 0);
    return 0;
  }
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::vector<Variant> variants{
      {"before: cvode, mobilities + projection", "cvode", false, false, -1},
      {"cvode, coordinates", "cvode", true, false, -1},
      {"erk, coordinates", "erk", true, false, -1},
      {"cvode, coordinates, stop at outputs", "cvode", true, true, -1},
      {"erk, coordinates, stop at outputs", "erk", true, true, -1},
      {"erk, coordinates, stop, no max step", "erk", true, true, 0},
      {"erk, coordinates, stop, rtol 1e-8", "erk", true, true, -1, 1e-8},
      {"erk, coordinates, stop, rtol 1e-9", "erk", true, true, -1, 1e-9},
  };
  std::vector<FreemanStudy> studies;
  for (const Variant& v : variants) {
    FreemanStudy s = base;
    s.integrator.method = v.method;
    s.step_coordinates = v.step_coordinates;
    s.integrator.stop_at_outputs = v.stop_at_outputs;
    if (v.max_step_s >= 0) s.integrator.max_step_s = v.max_step_s;
    if (v.rtol > 0) s.integrator.relative_tolerance = v.rtol, s.integrator.absolute_tolerance = v.rtol / 100;
    studies.push_back(s);
  }
  FreemanStudy ref_study = base;  // the former integrator at a tight tolerance
  ref_study.integrator.method = "cvode";
  ref_study.integrator.stop_at_outputs = false;
  ref_study.step_coordinates = true;
  ref_study.integrator.relative_tolerance = 1e-10;
  ref_study.integrator.absolute_tolerance = 1e-12;
  std::vector<std::unique_ptr<FreemanContext>> ctxs;
  for (const FreemanStudy& s : studies) ctxs.push_back(std::make_unique<FreemanContext>(s));
  const FreemanContext ref_ctx(ref_study);
  const Eigen::VectorXd v = ref_ctx.reference.q.col(1).head(ref_ctx.reference.N);  // trial 1's input
  const TrialResult ref = run_trial(ref_ctx, v, 0);

  const std::size_t nv = variants.size();
  std::vector<std::vector<double>> ms(nv), ratio(nv);
  std::vector<TrialResult> last(nv);
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> t(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const double t0 = bench::thread_cpu_s();
      last[i] = run_trial(*ctxs[i], v, 0);
      t[i] = 1e3 * (bench::thread_cpu_s() - t0);
      ms[i].push_back(t[i]);
    }
    for (std::size_t i = 0; i < nv; ++i) ratio[i].push_back(t[0] / t[i]);
  }
  std::printf("Freeman default trial 1 (configs/freeman_ilc.toml), thread CPU, %d interleaved rounds\n", rounds);
  std::printf("| variant | ms per trial (median) | min-max | speed-up vs before (median of per-round ratios) | steps | "
              "RHS | Jacobians | error-test failures | max abs d thu, d thf vs rtol 1e-10 (rad) | "
              "d RMS hand error (mm) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < nv; ++i) {
    const auto& st = last[i].stats.integrator;
    const double dthu = (last[i].thu - ref.thu).cwiseAbs().maxCoeff();
    const double dthf = (last[i].thf - ref.thf).cwiseAbs().maxCoeff();
    std::printf("| %s | %.2f | %.2f-%.2f | %.2f | %ld | %ld | %ld | %ld | %.2e, %.2e | %.1e |\n", variants[i].name,
                median(ms[i]), *std::min_element(ms[i].begin(), ms[i].end()),
                *std::max_element(ms[i].begin(), ms[i].end()), median(ratio[i]), st.steps, st.rhs_evaluations,
                st.jacobian_evaluations, st.error_test_failures, dthu, dthf,
                last[i].rms_hand_error_mm - ref.rms_hand_error_mm);
  }
  std::printf("reference (cvode, coordinates, rtol 1e-10): RMS hand error %.9f mm, %ld steps\n",
              ref.rms_hand_error_mm, ref.stats.integrator.steps);
  return 0;
}
