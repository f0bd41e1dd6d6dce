#include "arm_models/freeman/freeman_closed_form.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace fesarm {

namespace {
double D_of(const FreemanArmParameters& p, double thf) {  // 1 - cf² cγ²
  const double cf = std::cos(thf), cg = std::cos(p.gamma_rad);
  return 1.0 - cf * cf * cg * cg;
}
}  // namespace

void validate(const FreemanArmParameters& p) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("arm.") + name + " must be positive and finite");
  };
  if (!(p.gamma_rad > 0.0 && p.gamma_rad < 1.5))
    throw std::invalid_argument("arm.gamma_deg must be in (0, 86) deg (γ = 0 makes eq. (1) singular)");
  pos(p.l_u1_m, "l_u1_m");
  pos(p.l_u2_m, "l_u2_m");
  pos(p.l_f1_m, "l_f1_m");
  pos(p.l_f2_m, "l_f2_m");
  pos(p.m_u_kg, "m_u_kg");
  pos(p.m_f_kg, "m_f_kg");
  pos(p.I_u_kgm2, "I_u_kgm2");
  pos(p.I_f_kgm2, "I_f_kgm2");
  if (!(p.I_e_kgm2 >= 0.0) || !std::isfinite(p.I_e_kgm2)) throw std::invalid_argument("arm.I_e_kgm2 must be >= 0 and finite");
  const double sg = std::sin(p.gamma_rad), cg = std::cos(p.gamma_rad);
  if (p.I_u_kgm2 - p.I_e_kgm2 * sg * sg <= 0.0 || p.I_e_kgm2 > 2.0 * (p.I_u_kgm2 - p.I_e_kgm2 * sg * sg) / (cg * cg))
    throw std::invalid_argument("arm.I_u_kgm2 and arm.I_e_kgm2 give no physical upper-arm inertia");
  if (!(p.gravity_mps2 >= 0.0)) throw std::invalid_argument("arm.gravity_mps2 must be >= 0");
}

double freeman_alpha_rad(const FreemanArmParameters& p, double thf) {
  // eq. (1): cos α = cf sγ / sqrt(D), sin α = -sf / sqrt(D)
  return std::atan2(-std::sin(thf), std::cos(thf) * std::sin(p.gamma_rad));
}

double freeman_dalpha_dthetaf(const FreemanArmParameters& p, double thf) {
  return -std::sin(p.gamma_rad) / D_of(p, thf);
}

double freeman_beta_rad(const FreemanArmParameters& p, double thf) {
  // eq. (2): β = arccos(-cf cγ), written with atan2 for accuracy near 0, π
  return std::atan2(std::sqrt(D_of(p, thf)), -std::cos(thf) * std::cos(p.gamma_rad));
}

double freeman_dbeta_dthetaf(const FreemanArmParameters& p, double thf) {
  return -std::sin(thf) * std::cos(p.gamma_rad) / std::sqrt(D_of(p, thf));
}

double freeman_d2beta_dthetaf2(const FreemanArmParameters& p, double thf) {
  const double cg = std::cos(p.gamma_rad), cf = std::cos(thf), sf = std::sin(thf);
  const double D = D_of(p, thf), dD = 2.0 * cf * sf * cg * cg;
  return -cf * cg / std::sqrt(D) + 0.5 * sf * cg * dD / (D * std::sqrt(D));
}

Eigen::Vector3d freeman_elbow_axis(const FreemanArmParameters& p, double thf) {
  const double sg = std::sin(p.gamma_rad), cg = std::cos(p.gamma_rad);
  const double cf = std::cos(thf), sf = std::sin(thf);
  return Eigen::Vector3d(-sf * sg, cf * sg, -sf * cg) / std::sqrt(D_of(p, thf));  // eq. (3)
}

double freeman_c1(const FreemanArmParameters& p, double thf) {
  return p.m_f_kg * p.upper_arm_length_m() * std::cos(p.gamma_rad) * p.l_f1_m * std::sin(thf);  // eq. (6)
}

double freeman_c2(const FreemanArmParameters& p, double thf, bool printed) {
  const double sg = std::sin(p.gamma_rad), cg = std::cos(p.gamma_rad);
  const double cf = std::cos(thf), sf = std::sin(thf), D = D_of(p, thf);
  if (printed) return -2.0 * p.I_e_kgm2 * (sg * sg * cf * cf * cg * sf) / (D * D * D);  // eq. (6) as printed
  return -2.0 * p.I_e_kgm2 * (sg * sg * cg * cg * cf * sf) / (D * D * D);  // ½ ∂b3/∂ϑf
}

Eigen::Matrix2d freeman_mass_matrix(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                    bool cross) {
  const double cg = std::cos(p.gamma_rad), sg = std::sin(p.gamma_rad), cf = std::cos(q[1]);
  const double Lu = p.upper_arm_length_m(), D = D_of(p, q[1]);
  // eq. (6)
  const double b1 = p.m_u_kg * std::pow(p.l_u1_m * cg, 2) + p.I_u_kgm2 +
                    p.m_f_kg * (p.l_f1_m * p.l_f1_m + std::pow(Lu * cg, 2) + 2.0 * Lu * cg * p.l_f1_m * cf) +
                    p.I_f_kgm2;
  double b2 = p.m_f_kg * (p.l_f1_m * p.l_f1_m + Lu * cg * p.l_f1_m * cf) + p.I_f_kgm2;
  const double b3 = p.m_f_kg * p.l_f1_m * p.l_f1_m + p.I_f_kgm2 + p.I_e_kgm2 * std::pow(sg / D, 2);
  if (cross) b2 += p.I_e_kgm2 * sg * sg / D;
  Eigen::Matrix2d B;
  B << b1, b2, b2, b3;
  return B;
}

Eigen::Matrix2d freeman_coriolis_matrix(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& qd, bool cross, bool printed_c2) {
  const double c1 = freeman_c1(p, q[1]), c2 = freeman_c2(p, q[1], printed_c2);
  Eigen::Matrix2d C;  // eq. (5)
  C << -2.0 * c1 * qd[1], -c1 * qd[1], c1 * qd[0], c2 * qd[1];
  if (cross) {
    // Christoffel term of b2x = Ie sγ²/D in row 1: ∂b2x/∂ϑf ϑ̇f²
    const double sg = std::sin(p.gamma_rad), cg = std::cos(p.gamma_rad);
    const double cf = std::cos(q[1]), sf = std::sin(q[1]), D = D_of(p, q[1]);
    const double db2x = -p.I_e_kgm2 * sg * sg * (2.0 * cf * sf * cg * cg) / (D * D);
    C(0, 1) += db2x * qd[1];
  }
  return C;
}

Eigen::Vector2d freeman_hand_position(const FreemanArmParameters& p, const Eigen::Vector2d& q) {
  const double a = p.upper_arm_length_m() * std::cos(p.gamma_rad), Lf = p.forearm_length_m();
  return {a * std::cos(q[0]) + Lf * std::cos(q[0] + q[1]), a * std::sin(q[0]) + Lf * std::sin(q[0] + q[1])};
}

Eigen::Matrix2d freeman_jacobian(const FreemanArmParameters& p, const Eigen::Vector2d& q) {
  const double a = p.upper_arm_length_m() * std::cos(p.gamma_rad), Lf = p.forearm_length_m();
  const double su = std::sin(q[0]), cu = std::cos(q[0]);
  const double suf = std::sin(q[0] + q[1]), cuf = std::cos(q[0] + q[1]);
  Eigen::Matrix2d J;  // transpose of J^T in eq. (5)
  J << -a * su - Lf * suf, -Lf * suf, a * cu + Lf * cuf, Lf * cuf;
  return J;
}

Eigen::Vector2d freeman_jacobian_dot_qdot(const FreemanArmParameters& p, const Eigen::Vector2d& q,
                                          const Eigen::Vector2d& qd) {
  const double a = p.upper_arm_length_m() * std::cos(p.gamma_rad), Lf = p.forearm_length_m();
  const double wu = qd[0], wuf = qd[0] + qd[1];
  return {-a * std::cos(q[0]) * wu * wu - Lf * std::cos(q[0] + q[1]) * wuf * wuf,
          -a * std::sin(q[0]) * wu * wu - Lf * std::sin(q[0] + q[1]) * wuf * wuf};
}

Eigen::Vector2d freeman_inverse_kinematics(const FreemanArmParameters& p, const Eigen::Vector2d& x) {
  const double a = p.upper_arm_length_m() * std::cos(p.gamma_rad), Lf = p.forearm_length_m();
  const double r2 = x.squaredNorm();
  const double cf = (r2 - a * a - Lf * Lf) / (2.0 * a * Lf);
  if (!(cf >= -1.0 && cf <= 1.0)) throw std::domain_error("hand target out of reach");
  const double thf = std::acos(cf);  // elbow-bent branch ϑf >= 0
  const double thu = std::atan2(x[1], x[0]) - std::atan2(Lf * std::sin(thf), a + Lf * cf);
  return {thu, thf};
}

double freeman_max_reach_m(const FreemanArmParameters& p) {
  return p.upper_arm_length_m() * std::cos(p.gamma_rad) + p.forearm_length_m();
}

Eigen::Vector2d freeman_closed_form_accelerations(const FreemanArmParameters& p,
                                                  const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                                  double T_beta, const Eigen::Vector2d& h, bool cross) {
  const Eigen::Vector2d tau(0.0, T_beta * freeman_dbeta_dthetaf(p, q[1]));  // eq. (4)
  const Eigen::Matrix2d B = freeman_mass_matrix(p, q, cross);
  const Eigen::Matrix2d C = freeman_coriolis_matrix(p, q, qd, cross);
  return B.lu().solve(tau - C * qd - freeman_jacobian(p, q).transpose() * h);
}

}  // namespace fesarm
