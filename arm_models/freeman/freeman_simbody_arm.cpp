#include "arm_models/freeman/freeman_simbody_arm.h"

#include <cmath>

#include "arm_models/freeman/freeman_closed_form.h"

namespace fesarm {

namespace {
// Rotation whose z axis is the unit vector `z` and x axis the unit vector `x` (x ⟂ z).
S::Rotation frame_zx(const S::Vec3& z, const S::Vec3& x) {
  return S::Rotation(S::UnitVec3(z), S::ZAxis, S::Vec3(x), S::XAxis);
}
}  // namespace

FreemanSimbodyArm::FreemanSimbodyArm(const FreemanArmParameters& p)
    : p_(p),
      system_(std::make_unique<S::MultibodySystem>()),
      matter_(*system_),
      forces_(*system_),
      applied_(forces_, matter_) {
  validate(p_);
  const double sg = std::sin(p_.gamma_rad), cg = std::cos(p_.gamma_rad);
  const double Lu = p_.upper_arm_length_m(), Lf = p_.forearm_length_m();
  if (p_.gravity_mps2 > 0.0) S::Force::Gravity(forces_, matter_, S::Vec3(0, 0, -p_.gravity_mps2));

  // Shoulder carrier C: rotates with ϑu about the ground's vertical z; x_C
  // is the horizontal heading of the upper arm. A small point mass keeps the
  // carrier non-massless (it sits on the axis and adds no inertia).
  S::Body::Rigid carrier(S::MassProperties(1e-9, S::Vec3(0), S::Inertia(1e-14)));
  shoulder_ = S::MobilizedBody::Pin(matter_.updGround(), S::Transform(), carrier, S::Transform());

  // Upper arm H: z_H along the arm (e_u = cγ x_C - sγ z_C, depressed by γ);
  // at α = 0 the elbow axis x_H is horizontal (= y_C). Axisymmetric about
  // z_H: axial inertia Ie, transverse It with It cγ² + Ie sγ² = I_u (the
  // paper's inertia about the vertical through the CoM).
  const S::Vec3 e_u(cg, 0, -sg);
  const S::Rotation R_CH0 = frame_zx(e_u, S::Vec3(0, 1, 0));
  const double It = (p_.I_u_kgm2 - p_.I_e_kgm2 * sg * sg) / (cg * cg);
  const S::Vec3 com_u(0, 0, p_.l_u1_m);
  S::Body::Rigid upper(S::MassProperties(
      p_.m_u_kg, com_u,
      S::Inertia(It, It, p_.I_e_kgm2).shiftFromMassCenter(com_u, p_.m_u_kg)));
  humerus_ = S::MobilizedBody::Pin(shoulder_, S::Transform(R_CH0), upper, S::Transform());

  // Elbow: pin axis z_F = -x_H at the elbow (0, 0, Lu) in H; F frame
  // x_F = z_H, y_F = y_H. The forearm's long axis (its x) is then
  // cos θ z_H + sin θ y_H = -cos β z_H + sin β y_H for θ = π - β.
  const S::Rotation R_HF(S::Mat33(0, 0, -1,  //
                                  0, 1, 0,   //
                                  1, 0, 0),
                         true);
  // Forearm: slender along x, CoM at l_f1; transverse inertia I_f (the
  // paper's inertia about the vertical), negligible axial inertia.
  const S::Vec3 com_f(p_.l_f1_m, 0, 0);
  const double Iax = 1e-12;  // kg m^2, numerically zero
  S::Body::Rigid fore(S::MassProperties(
      p_.m_f_kg, com_f,
      S::Inertia(Iax, p_.I_f_kgm2, p_.I_f_kgm2).shiftFromMassCenter(com_f, p_.m_f_kg)));
  elbow_ = S::MobilizedBody::Pin(humerus_, S::Transform(R_HF, S::Vec3(0, 0, Lu)), fore, S::Transform());
  hand_in_forearm_ = S::Vec3(Lf, 0, 0);

  // Forearm in the horizontal plane: Q at the elbow's height z = -Lu sγ.
  S::Constraint::PointInPlane(matter_.updGround(), S::UnitVec3(0, 0, 1), -Lu * sg, elbow_,
                              hand_in_forearm_);

  default_state_ = system_->realizeTopology();
  system_->realizeModel(default_state_);
}

void FreemanSimbodyArm::set_mobilities(S::State& s, const Eigen::Vector3d& q3,
                                       const Eigen::Vector3d& u3) const {
  shoulder_.setOneQ(s, 0, q3[0]);
  humerus_.setOneQ(s, 0, q3[1]);
  elbow_.setOneQ(s, 0, q3[2]);
  shoulder_.setOneU(s, 0, u3[0]);
  humerus_.setOneU(s, 0, u3[1]);
  elbow_.setOneU(s, 0, u3[2]);
}

void FreemanSimbodyArm::set_minimal_state(S::State& s, const Eigen::Vector2d& q,
                                          const Eigen::Vector2d& qd) const {
  const double thf = q[1];
  const Eigen::Vector3d q3(q[0], freeman_alpha_rad(p_, thf), M_PI - freeman_beta_rad(p_, thf));
  const Eigen::Vector3d u3(qd[0], freeman_dalpha_dthetaf(p_, thf) * qd[1],
                           -freeman_dbeta_dthetaf(p_, thf) * qd[1]);
  set_mobilities(s, q3, u3);
}

Eigen::Vector2d FreemanSimbodyArm::measured_q(S::State& s) const {
  system_->realize(s, S::Stage::Position);
  const S::Vec3 f = elbow_.getBodyRotation(s).x();  // forearm long axis in ground
  const double thu = shoulder_.getOneQ(s, 0);
  double thf = std::atan2(f[1], f[0]) - thu;
  thf = std::remainder(thf, 2.0 * M_PI);
  return {thu, thf};
}

Eigen::Vector2d FreemanSimbodyArm::measured_qdot(S::State& s) const {
  system_->realize(s, S::Stage::Velocity);
  const double wu = shoulder_.getOneU(s, 0);
  return {wu, elbow_.getBodyAngularVelocity(s)[2] - wu};
}

Eigen::Vector3d FreemanSimbodyArm::hand_position_m(S::State& s) const {
  system_->realize(s, S::Stage::Position);
  const S::Vec3 x = elbow_.findStationLocationInGround(s, hand_in_forearm_);
  return {x[0], x[1], x[2]};
}

double FreemanSimbodyArm::constraint_error_m(S::State& s) const {
  return hand_position_m(s)[2] + p_.upper_arm_length_m() * std::sin(p_.gamma_rad);
}

Eigen::Vector2d FreemanSimbodyArm::accelerations(S::State& s, const Eigen::Vector2d& tau,
                                                 double T_beta,
                                                 const Eigen::Vector2d& hand_force) const {
  // Minimal generalized forces -> mobility forces F3 with N^T F3 = tau:
  // F3 = [τ_u, τ_f / α', 0] (α' = -sγ/D never vanishes for γ > 0).
  const double thf = measured_q(s)[1];
  S::Vector f(3);
  f[0] = tau[0];
  f[1] = tau[1] / freeman_dalpha_dthetaf(p_, thf);
  f[2] = -T_beta;  // θ = π - β: a torque increasing β is -T_β on θ
  applied_.setAllMobilityForces(s, f);
  applied_.clearAllBodyForces(s);
  applied_.addForceToBodyPoint(s, elbow_, hand_in_forearm_, S::Vec3(hand_force[0], hand_force[1], 0));
  system_->realize(s, S::Stage::Acceleration);
  const double au = shoulder_.getOneUDot(s, 0);
  return {au, elbow_.getBodyAngularAcceleration(s)[2] - au};
}

Eigen::Matrix2d FreemanSimbodyArm::reduced_mass_matrix(S::State& s) const {
  system_->realize(s, S::Stage::Position);
  S::Matrix M;
  matter_.calcM(s, M);
  const double thf = measured_q(s)[1];
  Eigen::Matrix<double, 3, 2> N = Eigen::Matrix<double, 3, 2>::Zero();
  N(0, 0) = 1.0;
  N(1, 1) = freeman_dalpha_dthetaf(p_, thf);
  N(2, 1) = -freeman_dbeta_dthetaf(p_, thf);
  Eigen::Matrix3d M3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M3(i, j) = M(i, j);
  return N.transpose() * M3 * N;
}

Eigen::Matrix2d FreemanSimbodyArm::hand_jacobian(S::State& s) const {
  system_->realize(s, S::Stage::Position);
  S::RowVector_<S::Vec3> JS;
  matter_.calcStationJacobian(s, elbow_.getMobilizedBodyIndex(), hand_in_forearm_, JS);
  const double thf = measured_q(s)[1];
  const double n1 = freeman_dalpha_dthetaf(p_, thf), n2 = -freeman_dbeta_dthetaf(p_, thf);
  Eigen::Matrix2d J;
  for (int r = 0; r < 2; ++r) {
    J(r, 0) = JS[0][r];
    J(r, 1) = JS[1][r] * n1 + JS[2][r] * n2;
  }
  return J;
}

}  // namespace fesarm
