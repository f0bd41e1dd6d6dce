// Closed-form validation of the constrained Simbody arm (Freeman eq. (1)-(6))
// and properties of the stimulated triceps (eq. (9)).
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "arm_models/freeman/freeman_closed_form.h"
#include "arm_models/freeman/freeman_simbody_arm.h"
#include "muscles/freeman_triceps.h"

using namespace fesarm;

namespace {
struct Sample {
  Eigen::Vector2d q, qd, h;
  double T;
};
std::vector<Sample> samples(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> thu(-1.0, 2.0), thf(0.2, 2.6), w(-1.5, 1.5), f(-10, 10), T(0, 5);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) out.push_back({{thu(rng), thf(rng)}, {w(rng), w(rng)}, {f(rng), f(rng)}, T(rng)});
  return out;
}
}  // namespace

TEST_CASE("Simbody arm: mobilities of eq. (1)-(2) satisfy the horizontal-forearm constraint", "[freeman][arm]") {
  FreemanArmParameters p;
  FreemanSimbodyArm arm(p);
  S::State s = arm.default_state();
  for (const Sample& x : samples(50)) {
    arm.set_minimal_state(s, x.q, x.qd);
    CHECK(std::abs(arm.constraint_error_m(s)) < 1e-12);
    const Eigen::Vector2d qm = arm.measured_q(s);
    CHECK(qm[0] == Approx(x.q[0]).margin(1e-12));
    CHECK(qm[1] == Approx(x.q[1]).margin(1e-12));
    const Eigen::Vector2d qdm = arm.measured_qdot(s);
    CHECK(qdm[0] == Approx(x.qd[0]).margin(1e-12));
    CHECK(qdm[1] == Approx(x.qd[1]).margin(1e-12));
    // eq. (1): cos α = cf sγ / sqrt(1 - cf² cγ²); eq. (2): β = arccos(-cf cγ)
    const double cf = std::cos(x.q[1]), cg = std::cos(p.gamma_rad), sg = std::sin(p.gamma_rad);
    CHECK(std::cos(freeman_alpha_rad(p, x.q[1])) == Approx(cf * sg / std::sqrt(1 - cf * cf * cg * cg)).margin(1e-12));
    CHECK(freeman_beta_rad(p, x.q[1]) == Approx(std::acos(-cf * cg)).margin(1e-12));
    // Hand position from the bodies vs k(q)
    const Eigen::Vector3d xh = arm.hand_position_m(s);
    const Eigen::Vector2d k = freeman_hand_position(p, x.q);
    CHECK(xh[0] == Approx(k[0]).margin(1e-12));
    CHECK(xh[1] == Approx(k[1]).margin(1e-12));
  }
  // A wrong α violates the constraint (the check can fail).
  arm.set_mobilities(s, Eigen::Vector3d(0.3, freeman_alpha_rad(p, 1.0) + 0.1, M_PI - freeman_beta_rad(p, 1.0)),
                     Eigen::Vector3d::Zero());
  CHECK(std::abs(arm.constraint_error_m(s)) > 1e-3);
}

TEST_CASE("Simbody arm: elbow angle, torque axis (eq. 3) and dβ/dϑf", "[freeman][arm]") {
  FreemanArmParameters p;
  for (double thf : {0.3, 0.9, 1.6, 2.4}) {
    const double h = 1e-6;
    CHECK(freeman_dbeta_dthetaf(p, thf) ==
          Approx((freeman_beta_rad(p, thf + h) - freeman_beta_rad(p, thf - h)) / (2 * h)).epsilon(1e-7));
    CHECK(freeman_d2beta_dthetaf2(p, thf) ==
          Approx((freeman_dbeta_dthetaf(p, thf + h) - freeman_dbeta_dthetaf(p, thf - h)) / (2 * h)).epsilon(1e-6));
    CHECK(freeman_dalpha_dthetaf(p, thf) ==
          Approx((freeman_alpha_rad(p, thf + h) - freeman_alpha_rad(p, thf - h)) / (2 * h)).epsilon(1e-7));
    CHECK(freeman_elbow_axis(p, thf).norm() == Approx(1.0).epsilon(1e-12));
    // τ2 of eq. (4) is T_β times the vertical component of the axis (eq. 3)
    CHECK(freeman_elbow_axis(p, thf)[2] == Approx(freeman_dbeta_dthetaf(p, thf)).epsilon(1e-12));
  }
}

TEST_CASE("Simbody arm: B, C, J^T of eq. (5)-(6) against the Simbody constrained dynamics", "[freeman][arm]") {
  SECTION("Ie = 0: the paper's closed form is exact") {
    FreemanArmParameters p;
    p.I_e_kgm2 = 0.0;
    p.I_u_kgm2 = 0.02;
    FreemanSimbodyArm arm(p);
    S::State s = arm.default_state();
    for (const Sample& x : samples(40)) {
      arm.set_minimal_state(s, x.q, x.qd);
      const Eigen::Matrix2d B = arm.reduced_mass_matrix(s), Bc = freeman_mass_matrix(p, x.q);
      CHECK((B - Bc).norm() < 1e-10);
      CHECK((arm.hand_jacobian(s) - freeman_jacobian(p, x.q)).norm() < 1e-12);
      // hand force on the arm is -h (eq. 8)
      const Eigen::Vector2d qdd = arm.accelerations(s, Eigen::Vector2d::Zero(), x.T, -x.h);
      const Eigen::Vector2d qddc = freeman_closed_form_accelerations(p, x.q, x.qd, x.T, x.h, false);
      CHECK((qdd - qddc).norm() < 1e-8 * (1 + qddc.norm()));
    }
  }
  SECTION("Ie > 0: exact once the axial-spin coupling the paper neglects is added") {
    FreemanArmParameters p;  // Ie = 0.005
    FreemanSimbodyArm arm(p);
    S::State s = arm.default_state();
    double paper_err = 0.0;
    for (const Sample& x : samples(40)) {
      arm.set_minimal_state(s, x.q, x.qd);
      const Eigen::Matrix2d B = arm.reduced_mass_matrix(s);
      CHECK((B - freeman_mass_matrix(p, x.q, true)).norm() < 1e-10);
      // b1 and b3 of eq. (6) are exact; only b2 differs, by Ie sγ²/D
      const Eigen::Matrix2d Bp = freeman_mass_matrix(p, x.q, false);
      CHECK(B(0, 0) == Approx(Bp(0, 0)).epsilon(1e-10));
      CHECK(B(1, 1) == Approx(Bp(1, 1)).epsilon(1e-10));
      const Eigen::Vector2d qdd = arm.accelerations(s, Eigen::Vector2d::Zero(), x.T, -x.h);
      const Eigen::Vector2d qddc = freeman_closed_form_accelerations(p, x.q, x.qd, x.T, x.h, true);
      CHECK((qdd - qddc).norm() < 1e-8 * (1 + qddc.norm()));
      paper_err = std::max(paper_err, (qdd - freeman_closed_form_accelerations(p, x.q, x.qd, x.T, x.h, false)).norm() /
                                          (1 + qddc.norm()));
    }
    // The neglected term is small (a few % of b2) but real: the test can tell.
    CHECK(paper_err > 1e-5);
    CHECK(paper_err < 0.1);
  }
  SECTION("minimal generalized forces are applied as N^T F3 = tau") {
    FreemanArmParameters p;
    FreemanSimbodyArm arm(p);
    S::State s = arm.default_state();
    const Sample x = samples(1)[0];
    arm.set_minimal_state(s, x.q, x.qd);
    // T_β on the elbow equals a generalized force τ2 = T_β β'(ϑf)
    const Eigen::Vector2d a1 = arm.accelerations(s, Eigen::Vector2d::Zero(), 2.0, Eigen::Vector2d::Zero());
    const Eigen::Vector2d a2 =
        arm.accelerations(s, Eigen::Vector2d(0, 2.0 * freeman_dbeta_dthetaf(p, x.q[1])), 0.0, Eigen::Vector2d::Zero());
    CHECK((a1 - a2).norm() < 1e-10);
  }
}

TEST_CASE("closed form: c2 is ½∂b3/∂ϑf, the printed eq. (6) c2 is not", "[freeman][arm]") {
  FreemanArmParameters p;
  for (double thf : {0.4, 1.0, 2.0}) {
    const double h = 1e-6;
    const Eigen::Vector2d q1(0, thf + h), q0(0, thf - h);
    const double db3 = (freeman_mass_matrix(p, q1)(1, 1) - freeman_mass_matrix(p, q0)(1, 1)) / (2 * h);
    CHECK(freeman_c2(p, thf) == Approx(0.5 * db3).epsilon(1e-6));
    CHECK(std::abs(freeman_c2(p, thf, true) - 0.5 * db3) > 1e-6 * std::abs(db3));
  }
}

TEST_CASE("inverse kinematics inverts k(q)", "[freeman][arm]") {
  FreemanArmParameters p;
  for (const Sample& x : samples(20)) {
    const Eigen::Vector2d q = freeman_inverse_kinematics(p, freeman_hand_position(p, x.q));
    CHECK(std::remainder(q[0] - x.q[0], 2 * M_PI) == Approx(0).margin(1e-10));
    CHECK(q[1] == Approx(x.q[1]).margin(1e-10));
  }
  CHECK_THROWS_AS(freeman_inverse_kinematics(p, Eigen::Vector2d(2.0, 0.0)), std::domain_error);
}

TEST_CASE("triceps: recruitment curve, activation dynamics and torque of eq. (9)", "[freeman][triceps]") {
  MuscleRegistry registry;
  register_builtin_muscles(registry);  // the triceps is a built-in model
  MuscleParameters mp{"triceps", 400.0, 0.1, 0.2};
  auto m = registry.make("freeman_triceps", mp, {});
  const auto& tri = dynamic_cast<const FreemanTricepsMuscle&>(*m);
  const FreemanTricepsConstants& k = tri.constants();
  CHECK(k.omega_n_radps == Approx(0.85 * M_PI));
  // h_IRC: zero below the threshold, monotone, invertible above it
  CHECK(freeman_h_irc_Nm(k, k.threshold_us / k.pulse_width_max_us * 0.99) == 0.0);
  double prev = 0.0;
  for (double u = k.threshold_us / k.pulse_width_max_us + 0.01; u < k.saturation_us / k.pulse_width_max_us; u += 0.01) {
    const double T = freeman_h_irc_Nm(k, u);
    CHECK(T > prev);
    prev = T;
    CHECK(freeman_h_irc_inverse(k, T) == Approx(u).epsilon(1e-9));
  }
  CHECK(freeman_h_irc_inverse(k, -1.0) == Approx(k.threshold_us / k.pulse_width_max_us));
  CHECK(freeman_h_irc_Nm(k, 1.0) == Approx(k.torque_max_Nm));
  // Activation: critically damped, unit DC gain, no overshoot; step response
  // g(t) = h (1 - (1 + ωn t) e^{-ωn t})
  const double u = 0.5, h = freeman_h_irc_Nm(k, u);
  double x[2] = {0, 0}, xd[2];
  MusclePathState path{tri.length_m(1.5), 0.0};
  const double dt = 1e-4;
  double gmax = 0;
  for (int i = 0; i < 40000; ++i) {  // RK4 for 4 s
    double k1[2], k2[2], k3[2], k4[2], y[2];
    tri.derivatives(x, u, path, k1);
    for (int j = 0; j < 2; ++j) y[j] = x[j] + 0.5 * dt * k1[j];
    tri.derivatives(y, u, path, k2);
    for (int j = 0; j < 2; ++j) y[j] = x[j] + 0.5 * dt * k2[j];
    tri.derivatives(y, u, path, k3);
    for (int j = 0; j < 2; ++j) y[j] = x[j] + dt * k3[j];
    tri.derivatives(y, u, path, k4);
    for (int j = 0; j < 2; ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    gmax = std::max(gmax, x[0]);
    if (i + 1 == 10000) {
      const double t = 1.0, wn = k.omega_n_radps;
      CHECK(x[0] == Approx(h * (1 - (1 + wn * t) * std::exp(-wn * t))).epsilon(1e-6));
    }
  }
  CHECK(gmax <= h * (1 + 1e-9));
  CHECK(x[0] == Approx(h).epsilon(1e-3));
  (void)xd;
  // Torque of eq. (9) against the documented curves with the default
  // constants written out (docs/freeman_ilc.md, Triceps): F_a =
  // exp(-((β - 1.75)/1.2)²) max(0, 1 - 0.15 β̇), F_p = -0.5 (β - 1) - 0.05 β̇.
  {
    const double g[2] = {2.0, 0.0}, zero[2] = {0.0, 0.0};
    // at the optimum angle and rest: the whole activation, plus F_p(1.75, 0) = -0.375
    CHECK(tri.torque_Nm(g, 1.75, 0.0) == Approx(2.0 - 0.375).epsilon(1e-12));
    // one width from the optimum, shortening at 2 rad/s: 2 e^{-1} · 0.7 - 0.5 · 1.95 - 0.1
    CHECK(tri.torque_Nm(g, 2.95, 2.0) == Approx(2.0 * std::exp(-1.0) * 0.7 - 0.975 - 0.1).epsilon(1e-12));
    // fast shortening (β̇ > 1/0.15): no active torque, only the passive part
    CHECK(tri.torque_Nm(g, 1.0, 10.0) == Approx(-0.5).epsilon(1e-12));
    // relaxed at the passive rest angle: no torque
    CHECK(tri.torque_Nm(zero, 1.0, 0.0) == Approx(0.0).margin(1e-15));
    // relaxed and stretched beyond rest: the passive elbow flexes (negative T_β)
    CHECK(tri.torque_Nm(zero, 2.0, 0.0) == Approx(-0.5).epsilon(1e-12));
    // the tendon force times the constant moment arm 0.02 m is the torque,
    // with β and β̇ recovered from the path L = 0.30 - 0.02 β
    MusclePathState p2{0.30 - 0.02 * 2.95, -0.02 * 2.0};
    CHECK(tri.force_N(g, p2) * 0.02 == Approx(tri.torque_Nm(g, 2.95, 2.0)).epsilon(1e-12));
  }
  // h_IRC at the documented points: 40 µs threshold, smoothstep to 8 N m at
  // 250 µs, so half way (145 µs) gives 4 N m
  CHECK(freeman_h_irc_Nm(k, 145.0 / 300.0) == Approx(4.0).epsilon(1e-12));
  CHECK(freeman_h_irc_Nm(k, 250.0 / 300.0) == Approx(8.0).epsilon(1e-12));
  CHECK(freeman_h_irc_Nm(k, 39.0 / 300.0) == 0.0);
  // Out-of-range constants are rejected by the registry
  CHECK_THROWS_AS(registry.make("freeman_triceps", mp, {{"omega_n_radps", -1.0}}), std::invalid_argument);
}
