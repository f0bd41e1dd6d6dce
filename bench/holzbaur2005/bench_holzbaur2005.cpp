// Benchmark: all 16 muscle lengths + moment arms (exact, forward-mode AD) +
// gravity torques at one posture (issue 26 target <= 20 us); then the
// engine's muscle paths and the 5-DoF dynamic right-hand side with the 16
// per-muscle paths against the one-pass path set (HolzbaurPathSet), side by
// side. Usage: bench_holzbaur2005 [repeats]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "engine/arm_system.h"
#include "engine/forward_dynamics.h"
#include "muscles/muscle_registry.h"

namespace {
double cpu_now_us() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}
// Median thread CPU time (us) per call of f over 5 rounds of n calls.
template <class F>
double median_cpu_us(int n, F&& f) {
  std::vector<double> t;
  for (int rep = 0; rep < 5; ++rep) {
    const double c0 = cpu_now_us();
    for (int i = 0; i < n; ++i) f();
    t.push_back((cpu_now_us() - c0) / n);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}
class Constant final : public fesarm::Controller {  // excitation 0.2 on every muscle
 public:
  void compute(const fesarm::ControllerInput&, fesarm::ControllerOutput& out) const override { out.excitation.setConstant(0.2); }
};
}  // namespace

int main(int argc, char** argv) {
  // "dump": print every engine path result and right-hand side at 200 states
  // with %.17g (for a bit-for-bit comparison of two builds), then exit.
  const bool dump = argc > 1 && std::string(argv[1]) == "dump";
  const int n = argc > 1 && !dump ? std::atoi(argv[1]) : 2000;
  fesarm::HolzbaurArmOptions o;
  o.osim_path = fesarm::holzbaur2005_default_osim_path();
  const auto arm = fesarm::HolzbaurArm::load(o);
  auto data = fesarm::make_holzbaur_data(*arm);
  Eigen::VectorXd q(5);
  q << 0.3, 0.7, -0.3, 1.1, 0.4;  // rad
  double sink = 0.0;
  if (dump) {
    fesarm::MuscleRegistry reg;
    fesarm::register_builtin_muscles(reg);
    fesarm::ModelSpec spec_set = fesarm::make_holzbaur2005_spec(arm, reg);
    fesarm::ModelSpec spec_each = fesarm::make_holzbaur2005_spec(arm, reg);
    spec_each.path_set = nullptr;
    const auto model_set = fesarm::build_model(std::move(spec_set));
    const auto model_each = fesarm::build_model(std::move(spec_each));
    const Constant controller;
    fesarm::ArmSystem sys_set(*model_set, controller), sys_each(*model_each, controller);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<double> y(static_cast<std::size_t>(sys_set.size())), ydot(y.size());
    for (int k = 0; k < 200; ++k) {
      for (int i = 0; i < 5; ++i) {
        y[static_cast<std::size_t>(i)] = arm->range_min()[i] + u01(rng) * (arm->range_max()[i] - arm->range_min()[i]);
        y[static_cast<std::size_t>(5 + i)] = 2.0 * u01(rng) - 1.0;
      }
      for (std::size_t c = 10; c < y.size(); ++c) y[c] = u01(rng);
      for (fesarm::ArmSystem* sys : {&sys_each, &sys_set}) {
        sys->rhs(0.0, y.data(), ydot.data());
        const fesarm::Data& d = sys->data();
        for (int i = 0; i < 16; ++i) {
          std::printf("L %.17g r", d.muscle_length_m[i]);
          for (int j = 0; j < 5; ++j) std::printf(" %.17g", d.moment_arm_m(i, j));
          std::printf("\n");
        }
        std::printf("ydot");
        for (double v : ydot) std::printf(" %.17g", v);
        std::printf("\n");
      }
    }
    return 0;
  }
  std::vector<double> us, cpu_us;
  // Thread CPU time as well as wall time: on a shared machine the wall time
  // includes time the thread was descheduled.
  auto cpu_now = [] { timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec * 1e6 + t.tv_nsec * 1e-3; };
  for (int rep = 0; rep < 5; ++rep) {
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      fesarm::compute_muscle_geometry_and_gravity(*arm, data, q);
      sink += data.length_m[0] + data.moment_arm_m(3, 1) + data.gravity_torque_Nm[1];
    }
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / n);
    cpu_us.push_back((cpu_now() - c0) / n);
  }
  std::sort(us.begin(), us.end());
  std::sort(cpu_us.begin(), cpu_us.end());
  // dR/dq (second derivatives), for reference.
  const auto t2 = std::chrono::steady_clock::now();
  for (int i = 0; i < n / 10; ++i) sink += fesarm::moment_arm_derivatives(*arm, data, q)[1](0, 1);
  const auto t3 = std::chrono::steady_clock::now();
  const double us_dr = std::chrono::duration<double, std::micro>(t3 - t2).count() / (n / 10);
  std::printf("holzbaur2005: 16 lengths + moment arms + gravity: wall median %.1f us (best %.1f), thread CPU median %.1f us (best %.1f) (%d calls x 5)\n",
              us[2], us[0], cpu_us[2], cpu_us[0], n);
  std::printf("holzbaur2005: dR/dq (16 x 5 x 5, exact second derivatives): %.1f us\n", us_dr);

  // The engine: compute_muscle_paths and the dynamic right-hand side (ArmSystem::rhs,
  // McLean 2003 muscles, excitation 0.2), per-muscle paths vs the path set.
  fesarm::MuscleRegistry reg;
  fesarm::register_builtin_muscles(reg);
  fesarm::ModelSpec spec_set = fesarm::make_holzbaur2005_spec(arm, reg);
  fesarm::ModelSpec spec_each = fesarm::make_holzbaur2005_spec(arm, reg);
  spec_each.path_set = nullptr;  // the former way: each muscle's HolzbaurMusclePath
  const auto model_set = fesarm::build_model(std::move(spec_set));
  const auto model_each = fesarm::build_model(std::move(spec_each));
  const Constant controller;
  fesarm::ArmSystem sys_set(*model_set, controller), sys_each(*model_each, controller);
  std::vector<double> y(static_cast<std::size_t>(sys_set.size()), 0.05), ydot(y.size());
  for (int i = 0; i < 5; ++i) { y[static_cast<std::size_t>(i)] = q[i]; y[static_cast<std::size_t>(5 + i)] = 0.1 * (i + 1); }
  const int m = std::max(n / 20, 10);
  for (int round = 0; round < 3; ++round) {
    double paths[2], rhs[2], jac[2];
    fesarm::ArmSystem* systems[2] = {&sys_each, &sys_set};
    for (int v = 0; v < 2; ++v) {
      fesarm::ArmSystem& sys = *systems[v];
      fesarm::Data& d = sys.data();
      d.q = q;
      d.u.setConstant(0.1);
      double qj = 0.0;
      paths[v] = median_cpu_us(m, [&] {  // a new posture each call (no repeated q)
        qj += 1e-9;
        d.q[0] = q[0] + qj;
        fesarm::compute_muscle_paths(sys.model(), d);
        sink += d.moment_arm_m(3, 1);
      });
      rhs[v] = median_cpu_us(m, [&] {
        y[0] += 1e-9;
        sys.rhs(0.0, y.data(), ydot.data());
        sink += ydot[7];
      });
      // A finite-difference Jacobian's sweep: one rhs per state, each state perturbed in turn.
      jac[v] = median_cpu_us(std::max(m / 10, 3), [&] {
        y[0] += 1e-9;
        for (std::size_t c = 0; c < y.size(); ++c) {
          const double keep = y[c];
          y[c] += 1e-7;
          sys.rhs(0.0, y.data(), ydot.data());
          y[c] = keep;
          sink += ydot[7];
        }
      });
    }
    std::printf("engine round %d: compute_muscle_paths per muscle %.1f us, path set %.1f us (x%.2f); "
                "rhs %.1f -> %.1f us (x%.2f); FD-Jacobian sweep (%zu rhs) %.0f -> %.0f us (x%.2f)\n",
                round + 1, paths[0], paths[1], paths[0] / paths[1], rhs[0], rhs[1], rhs[0] / rhs[1], y.size(), jac[0],
                jac[1], jac[0] / jac[1]);
  }
  std::printf("(checksum %g)\n", sink);
  return 0;
}
