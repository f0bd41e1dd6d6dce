#include "studies/freeman_ilc/linear_design.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace fesarm {

namespace {
std::complex<double> polyval(const Eigen::VectorXd& p, std::complex<double> s) {
  std::complex<double> r = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) r = r * s + p[i];
  return r;
}
}  // namespace

std::complex<double> freeman_G(const DesignSettings& d, double ratio, std::complex<double> s) {
  const double wn = d.omega_n_radps, K = d.K_B2_Nms_per_rad, b = ratio * K;
  return wn * wn / (s * s + 2.0 * wn * s + wn * wn) / (s * (b * s + K));  // eq. (21)
}

ClosedLoopModel closed_loop_with_gains(const DesignSettings& d, double ratio, double Kp, double Kd) {
  const double wn = d.omega_n_radps, K = d.K_B2_Nms_per_rad, b = ratio * K;
  ClosedLoopModel m;
  m.ratio_s = ratio;
  m.Kp = Kp;
  m.Kd = Kd;
  // denominator of G: (s² + 2ωn s + ωn²)(b s² + K s)
  Eigen::VectorXd dG(5);
  dG << b, K + 2 * wn * b, 2 * wn * K + wn * wn * b, wn * wn * K, 0.0;
  m.num = Eigen::VectorXd::Zero(5);
  m.num[3] = wn * wn * Kd;
  m.num[4] = wn * wn * Kp;
  m.den = dG + m.num;  // P = C G / (1 + C G)
  const int n = 4;
  m.A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) m.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) m.A(n - 1, j) = -m.den[n - j] / m.den[0];
  m.B = Eigen::VectorXd::Zero(n);
  m.B[n - 1] = 1.0;
  m.C = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) m.C[j] = m.num[n - j] / m.den[0];
  // bandwidth and peak on a log grid, refined by bisection
  const int M = 4000;
  double prev_w = 1e-4;
  bool found = false;
  for (int i = 0; i <= M; ++i) {
    const double w = 1e-4 * std::pow(1e7, double(i) / M);
    const double g = std::abs(evaluate(m, {0.0, w}));
    m.peak_gain = std::max(m.peak_gain, g);
    if (!found && g < 1.0 / std::sqrt(2.0)) {
      double lo = prev_w, hi = w;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(evaluate(m, {0.0, mid})) < 1.0 / std::sqrt(2.0) ? hi : lo) = mid;
      }
      m.bandwidth_Hz = 0.5 * (lo + hi) / (2.0 * M_PI);
      found = true;
    }
    prev_w = w;
  }
  return m;
}

ClosedLoopModel design_closed_loop(const DesignSettings& d, double ratio) {
  if (!(ratio > 0.0)) throw std::invalid_argument("design ratio must be > 0");
  const double wn = d.omega_n_radps, K = d.K_B2_Nms_per_rad, b = ratio * K;
  // Ziegler-Nichols: ωu where arg G(jω) = -π, i.e. 2 atan(ω/ωn) + atan(bω/K) = π/2
  double lo = 1e-8, hi = 1e4;
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    const double phase = 2.0 * std::atan(mid / wn) + std::atan(b * mid / K);
    (phase > 0.5 * M_PI ? hi : lo) = mid;
  }
  const double wu = std::sqrt(lo * hi);
  const double Ku = 1.0 / std::abs(freeman_G(d, ratio, {0.0, wu}));
  const double Tu = 2.0 * M_PI / wu;
  const double Kp = d.zn_kp_factor * Ku;
  const double Kd = Kp * d.zn_td_factor * Tu;
  ClosedLoopModel m = closed_loop_with_gains(d, ratio, Kp, Kd);
  m.ultimate_gain = Ku;
  m.ultimate_period_s = Tu;
  return m;
}

std::complex<double> evaluate(const ClosedLoopModel& m, std::complex<double> s) {
  return polyval(m.num, s) / polyval(m.den, s);
}

DiscreteModel discretise_zoh(const ClosedLoopModel& m, double Ts) {
  const int n = static_cast<int>(m.A.rows());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = m.A * Ts;
  M.topRightCorner(n, 1) = m.B * Ts;
  const Eigen::MatrixXd E = M.exp();
  DiscreteModel d;
  d.Phi = E.topLeftCorner(n, n);
  d.Gamma = E.topRightCorner(n, 1);
  d.C = m.C;
  d.Ts_s = Ts;
  return d;
}

std::complex<double> evaluate(const DiscreteModel& m, double w) {
  const int n = static_cast<int>(m.Phi.rows());
  const std::complex<double> z = std::exp(std::complex<double>(0.0, w * m.Ts_s));
  Eigen::MatrixXcd zI = Eigen::MatrixXcd::Identity(n, n) * z - m.Phi.cast<std::complex<double>>();
  const Eigen::VectorXcd x = zI.partialPivLu().solve(m.Gamma.cast<std::complex<double>>());
  return z * (m.C.cast<std::complex<double>>().transpose() * x)(0);
}

Eigen::VectorXd simulate(const DiscreteModel& m, const Eigen::VectorXd& v) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.Phi.rows()), y(v.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    x = m.Phi * x + m.Gamma * v[k];
    y[k] = m.C.dot(x);
  }
  return y;
}

Eigen::VectorXd adjoint(const DiscreteModel& m, const Eigen::VectorXd& e) {
  // P*(z) by time reversal: for a lower-triangular Toeplitz G, G^T = J G J.
  const Eigen::VectorXd r = simulate(m, e.reverse());
  return r.reverse();
}

Eigen::MatrixXd lifted_matrix(const DiscreteModel& m, int N) {
  Eigen::VectorXd h(N);
  Eigen::VectorXd x = m.Gamma;
  for (int i = 0; i < N; ++i) {
    h[i] = m.C.dot(x);  // Markov parameter C Φ^i Γ
    x = m.Phi * x;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j) G(i, j) = h[i - j];
  return G;
}

double convergence_criterion(const DiscreteModel& m, double beta, double w) {
  const std::complex<double> P = evaluate(m, w);
  return std::abs(1.0 - beta * P * std::conj(P));  // eq. (23)
}

}  // namespace fesarm
