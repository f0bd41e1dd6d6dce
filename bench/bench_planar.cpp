// Benchmark (Release): one 2-s PD reaching movement of the Jagodnik 2010
// arm and one right-hand-side call, (a) through the engine with its default
// pin-tree fast path (engine/pin_tree.h), (b) through the engine with
// Simbody's realize() in every call, and (c) with a hand-written closed-form
// right-hand side (same muscles, same controller, same CVODE settings) -- the
// limit to beat. Prints a Markdown table for bench/RESULTS.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "arm_models/jagodnik2010_arm.h"
#include "engine/arm_system.h"
#include "engine/integrator.h"
#include "engine/pd_controller.h"
#include "engine/simulate.h"
#include "muscles/mclean2003_muscle.h"

using namespace fesarm;
using Clock = std::chrono::steady_clock;

namespace {

Eigen::MatrixXd example_gains() {
  Eigen::MatrixXd G(6, 4);
  G << -1, 0, -0.2, 0, 1, 0, 0.2, 0, -1, -1, -0.2, -0.2, 1, 1, 0.2, 0.2, 0, 1, 0, 0.2, 0, -1, 0, -0.2;
  return G;
}

// Closed-form arm: M(phi) phidd = R F - c(phi, phid), written by hand.
class ClosedFormArm final : public OdeProblem {
 public:
  ClosedFormArm(const Eigen::MatrixXd& G, const Eigen::Vector2d& target) : G_(G), target_(target) {
    for (const auto& row : jagodnik2010_muscles()) {
      muscles_.emplace_back(MuscleParameters{row.name, row.max_force_N, row.optimal_fibre_length_m,
                                             row.tendon_slack_length_m},
                            McLean2003Constants{});
      a0_.push_back(row.a0_m);
      d1_.push_back(row.d1_m);
      d2_.push_back(row.d2_m);
    }
    const PlanarSegment u = jagodnik2010_upper_arm(), f = jagodnik2010_forearm();
    k1_ = u.inertia_com_kgm2 + u.mass_kg * u.com_from_joint_m * u.com_from_joint_m + f.inertia_com_kgm2 +
          f.mass_kg * (u.length_m * u.length_m + f.com_from_joint_m * f.com_from_joint_m);
    k2_ = f.mass_kg * u.length_m * f.com_from_joint_m;
    k3_ = f.inertia_com_kgm2 + f.mass_kg * f.com_from_joint_m * f.com_from_joint_m;
  }
  int size() const override { return 16; }
  int rhs(double, const double* y, double* ydot) override {
    const double p1 = y[0], p2 = y[1], w1 = y[2], w2 = y[3];
    double t1 = 0, t2 = 0;
    for (int i = 0; i < 6; ++i) {
      const double L = a0_[i] - d1_[i] * p1 - d2_[i] * p2;
      const double Ldot = -d1_[i] * w1 - d2_[i] * w2;
      double u = G_(i, 0) * (p1 - target_[0]) + G_(i, 1) * (p2 - target_[1]) + G_(i, 2) * w1 + G_(i, 3) * w2;
      u = std::min(std::max(u, 0.0), 1.0);
      const double* x = y + 4 + 2 * i;
      const double F = muscles_[i].force_N(x, {L, Ldot});
      muscles_[i].derivatives(x, u, {L, Ldot}, ydot + 4 + 2 * i);
      t1 += d1_[i] * F;
      t2 += d2_[i] * F;
    }
    const double c = std::cos(p2), s = std::sin(p2);
    const double M11 = k1_ + 2 * k2_ * c, M12 = k3_ + k2_ * c, M22 = k3_;
    const double b1 = t1 + k2_ * s * (2 * w1 * w2 + w2 * w2), b2 = t2 - k2_ * s * w1 * w1;
    const double det = M11 * M22 - M12 * M12;
    ydot[0] = w1;
    ydot[1] = w2;
    ydot[2] = (M22 * b1 - M12 * b2) / det;
    ydot[3] = (M11 * b2 - M12 * b1) / det;
    return 0;
  }

 private:
  Eigen::MatrixXd G_;
  Eigen::Vector2d target_;
  std::vector<McLean2003Muscle> muscles_;
  std::vector<double> a0_, d1_, d2_;
  double k1_, k2_, k3_;
};

template <class F>
double median_seconds(int reps, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct MovementResult {
  double ms;
  long rhs_calls;
  long steps;
  std::vector<double> final_y;
};

MovementResult time_movement(OdeProblem& p, const std::vector<double>& y0, int reps) {
  IntegratorSettings s;  // defaults: CVODE BDF, rtol 1e-6, atol 1e-8
  std::vector<double> y(y0.size());
  IntegratorStats st;
  const double sec = median_seconds(reps, [&] {
    auto integ = make_integrator(s, p);
    integ->initialize(0.0, y0.data());
    for (int k = 1; k <= 2000; ++k) integ->advance(0.001 * k, y.data());  // 1 ms output grid
    st = integ->stats();
  });
  return {1e3 * sec, st.rhs_evaluations, st.steps, y};
}

double time_rhs_us(OdeProblem& p, const std::vector<double>& y0, int calls) {
  std::vector<double> ydot(y0.size());
  std::vector<double> y = y0;
  const double sec = median_seconds(5, [&] {
    for (int k = 0; k < calls; ++k) {
      y[0] = y0[0] + 1e-9 * k;  // defeat any caching
      p.rhs(0.0, y.data(), ydot.data());
    }
  });
  return 1e6 * sec / calls;
}

}  // namespace

int main() {
  MuscleRegistry registry;
  register_builtin_muscles(registry);
  auto model = build_model(make_jagodnik2010_arm({}, registry));
  ModelSpec simbody_spec = make_jagodnik2010_arm({}, registry);
  simbody_spec.allow_pin_tree_dynamics = false;  // Simbody's realize() in every RHS
  auto simbody_model = build_model(std::move(simbody_spec));
  if (!model->pin_tree() || simbody_model->pin_tree()) {
    std::fprintf(stderr, "bench_planar: expected the pin-tree fast path on the default arm only\n");
    return 1;
  }
  const Eigen::Vector2d target(80 * M_PI / 180, 80 * M_PI / 180);
  PDController pd(example_gains(), target);
  ArmSystem engine(*model, pd);
  ArmSystem engine_simbody(*simbody_model, pd);
  InitialCondition ic;
  ic.q_rad = Eigen::Vector2d(20 * M_PI / 180, 20 * M_PI / 180);
  const std::vector<double> y0 = initial_state(engine, ic, pd);
  ClosedFormArm closed(example_gains(), target);

  const double rhs_engine = time_rhs_us(engine, y0, 200000);
  const double rhs_simbody = time_rhs_us(engine_simbody, y0, 100000);
  const double rhs_closed = time_rhs_us(closed, y0, 200000);
  const MovementResult mv_engine = time_movement(engine, y0, 21);
  const MovementResult mv_simbody = time_movement(engine_simbody, y0, 21);
  const MovementResult mv_closed = time_movement(closed, y0, 21);
  double diff = 0.0, diff_simbody = 0.0;
  for (int i = 0; i < 2; ++i) {
    diff = std::max(diff, std::fabs(mv_engine.final_y[i] - mv_closed.final_y[i]));
    diff_simbody = std::max(diff_simbody, std::fabs(mv_simbody.final_y[i] - mv_closed.final_y[i]));
  }

  std::printf("| quantity | engine, pin tree (default) | engine, Simbody realize() | closed form | "
              "pin tree / closed | Simbody / closed |\n|---|---|---|---|---|---|\n");
  std::printf("| µs per RHS call | %.3f | %.3f | %.3f | %.2f | %.2f |\n", rhs_engine, rhs_simbody, rhs_closed,
              rhs_engine / rhs_closed, rhs_simbody / rhs_closed);
  std::printf("| RHS calls per movement | %ld | %ld | %ld | %.2f | %.2f |\n", mv_engine.rhs_calls,
              mv_simbody.rhs_calls, mv_closed.rhs_calls, double(mv_engine.rhs_calls) / mv_closed.rhs_calls,
              double(mv_simbody.rhs_calls) / mv_closed.rhs_calls);
  std::printf("| CVODE steps per movement | %ld | %ld | %ld | | |\n", mv_engine.steps, mv_simbody.steps,
              mv_closed.steps);
  std::printf("| ms per 2-s movement | %.3f | %.3f | %.3f | %.2f | %.2f |\n", mv_engine.ms, mv_simbody.ms,
              mv_closed.ms, mv_engine.ms / mv_closed.ms, mv_simbody.ms / mv_closed.ms);
  std::printf("\nfinal joint angles agree with the closed form to %.2e rad (pin tree), %.2e rad (Simbody)\n",
              diff, diff_simbody);
  return diff < 1e-5 && diff_simbody < 1e-5 ? 0 : 1;
}
