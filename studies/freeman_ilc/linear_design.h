#pragma once
// Linear design models of Freeman et al. sec. 5: G(s) of eq. (21), a PD
// controller tuned by Ziegler-Nichols (ultimate-gain rules), the closed loop
// P(s) = C G / (1 + C G), its ZOH discretisation, the lifted plant and its
// adjoint by time reversal (eq. (22)), and the criterion of eq. (23).
#include <complex>
#include <vector>

#include <Eigen/Core>

namespace fesarm {

struct DesignSettings {
  double omega_n_radps = 0.85 * 3.14159265358979323846;  // activation ωn (paper)
  double K_B2_Nms_per_rad = 8.0;                          // elbow damping by the robot
  double zn_kp_factor = 0.8;                              // Z-N PD: Kp = 0.8 Ku
  double zn_td_factor = 0.125;                            //         Td = Tu / 8
};

// G(s) = ωn²/(s² + 2 ωn s + ωn²) · 1/(s((b3 + K_M2) s + K_B2)), eq. (21),
// with (b3 + K_M2) = ratio · K_B2.
std::complex<double> freeman_G(const DesignSettings& d, double ratio_s, std::complex<double> s);

struct ClosedLoopModel {
  double ratio_s = 0;                 // (b3 + K_M2)/K_B2
  double ultimate_gain = 0, ultimate_period_s = 0;  // Z-N Ku, Tu
  double Kp = 0, Kd = 0;              // C(s) = Kp + Kd s
  Eigen::VectorXd num, den;           // P(s) polynomials, highest power first
  Eigen::MatrixXd A;                  // continuous state space of P (controllable form)
  Eigen::VectorXd B, C;
  double bandwidth_Hz = 0;            // first frequency where |P| < 1/sqrt(2)
  double peak_gain = 0;               // max |P(jω)|
};

ClosedLoopModel design_closed_loop(const DesignSettings& d, double ratio_s);
// Closed loop with given PD gains (e.g. the matched controller on another G).
ClosedLoopModel closed_loop_with_gains(const DesignSettings& d, double ratio_s, double Kp, double Kd);
std::complex<double> evaluate(const ClosedLoopModel& m, std::complex<double> s);

// Discrete SISO model x+ = Φ x + Γ v, ỹ_k = C x_{k+1} (one-sample shift, D = 0):
// the lifted G maps v_0..v_{N-1} to y_1..y_N and is lower-triangular Toeplitz.
struct DiscreteModel {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma, C;
  double Ts_s = 0;
};
DiscreteModel discretise_zoh(const ClosedLoopModel& m, double Ts_s);
std::complex<double> evaluate(const DiscreteModel& m, double omega_radps);  // P(e^{jωTs}), shift included
// y = G v (zero initial state).
Eigen::VectorXd simulate(const DiscreteModel& m, const Eigen::VectorXd& v);
// G^T e by time reversal: reverse e, run the model, reverse (G^T = J G J).
Eigen::VectorXd adjoint(const DiscreteModel& m, const Eigen::VectorXd& e);
// The lifted matrix (N x N), for tests and norm-optimal ILC.
Eigen::MatrixXd lifted_matrix(const DiscreteModel& m, int N);
// |1 - β P(e^{jωTs}) P*(e^{jωTs})| = |1 - β |P|²|, eq. (23).
double convergence_criterion(const DiscreteModel& m, double beta, double omega_radps);

}  // namespace fesarm
