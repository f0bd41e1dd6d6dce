#include "arm_models/holzbaur2005/arm_statics.h"

#include <stdexcept>

#include "arm_models/holzbaur2005/arm_eval.h"

namespace fesarm {

using holz::D1;
using holz::D2;
using holz::V3;

namespace {

void check(const Eigen::VectorXd& q) {
  if (q.size() != kHolzbaurDofs) throw std::invalid_argument("holzbaur2005: q must have 5 entries");
}

template <class T>
holz::Kinematics<T> kinematics(const HolzbaurArm& arm, const Eigen::VectorXd& q, bool full = false) {
  check(q);
  T qs[kHolzbaurDofs];
  holz::seed(q.data(), qs);
  holz::Kinematics<T> k;
  holz::eval_kinematics(arm, qs, k, full);
  return k;
}

template <class T>
V3<T> endpoint(const HolzbaurArm& arm, const holz::Kinematics<T>& k) {
  return holz::apply(k.X_TB[static_cast<std::size_t>(arm.endpoint_body())], arm.endpoint_in_body());
}

template <class T>
V3<T> palm(const HolzbaurArm& arm, const holz::Kinematics<T>& k) {
  const auto& R = k.X_TB[static_cast<std::size_t>(arm.hand_body())].R;
  return R * V3<T>::from(arm.palm_normal_in_hand());
}

template <class T>
T potential(const HolzbaurArm& arm, const holz::Kinematics<T>& k) {
  T V = T(0.0);
  const double g = arm.options().gravity_mps2;
  for (const HolzbaurSegment& s : arm.segments()) {
    const V3<T> c = holz::apply(k.X_TB[static_cast<std::size_t>(s.body)], s.p_BCm);
    V = V + (s.mass_kg * g) * c[1];
  }
  return V;
}

}  // namespace

Eigen::Vector3d endpoint_position_m(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  const auto k = kinematics<double>(arm, q);
  data.q = q;
  const V3<double> p = endpoint(arm, k);
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

Matrix35d endpoint_jacobian(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  const auto k = kinematics<D1>(arm, q);
  data.q = q;
  const V3<D1> p = endpoint(arm, k);
  Matrix35d J;
  for (int i = 0; i < 3; ++i) for (int j = 0; j < kHolzbaurDofs; ++j) J(i, j) = p[i].d[j];
  return J;
}

std::array<Matrix35d, kHolzbaurDofs> endpoint_jacobian_derivative(const HolzbaurArm& arm, HolzbaurData& data,
                                                                  const Eigen::VectorXd& q) {
  const auto k = kinematics<D2>(arm, q);
  data.q = q;
  const V3<D2> p = endpoint(arm, k);
  std::array<Matrix35d, kHolzbaurDofs> dJ;
  for (int kk = 0; kk < kHolzbaurDofs; ++kk)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < kHolzbaurDofs; ++j) dJ[kk](i, j) = p[i].d[j].d[kk];
  return dJ;
}

Eigen::Vector3d palm_normal(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  const auto k = kinematics<double>(arm, q);
  data.q = q;
  const V3<double> n = palm(arm, k);
  return Eigen::Vector3d(n[0], n[1], n[2]);
}

Matrix35d palm_normal_jacobian(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  const auto k = kinematics<D1>(arm, q);
  data.q = q;
  const V3<D1> n = palm(arm, k);
  Matrix35d J;
  for (int i = 0; i < 3; ++i) for (int j = 0; j < kHolzbaurDofs; ++j) J(i, j) = n[i].d[j];
  return J;
}

double potential_energy_J(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  data.q = q;
  return potential(arm, kinematics<double>(arm, q));
}

Eigen::Matrix<double, kHolzbaurDofs, 1> gravity_torque_Nm(const HolzbaurArm& arm, HolzbaurData& data,
                                                          const Eigen::VectorXd& q) {
  data.q = q;
  const D1 V = potential(arm, kinematics<D1>(arm, q));
  Eigen::Matrix<double, kHolzbaurDofs, 1> g;
  for (int j = 0; j < kHolzbaurDofs; ++j) g[j] = -V.d[j];
  return g;
}

Matrix5d gravity_torque_derivative(const HolzbaurArm& arm, HolzbaurData& data, const Eigen::VectorXd& q) {
  data.q = q;
  const D2 V = potential(arm, kinematics<D2>(arm, q));
  Matrix5d H;
  for (int j = 0; j < kHolzbaurDofs; ++j)
    for (int kk = 0; kk < kHolzbaurDofs; ++kk) H(j, kk) = -V.d[j].d[kk];
  return H;
}

BodyPose body_pose(const HolzbaurArm& arm, const Eigen::VectorXd& q, const std::string& body) {
  const int b = arm.osim().body_index(body);
  if (b < 0) throw std::invalid_argument("holzbaur2005: no body '" + body + "'");
  const auto& order = arm.body_order();
  if (b != 0 && std::find(order.begin(), order.end(), b) == order.end())
    throw std::invalid_argument("holzbaur2005: body '" + body + "' is not evaluated by this arm");
  const auto k = kinematics<double>(arm, q, true);
  BodyPose p;
  for (int i = 0; i < 3; ++i) {
    p.p_TB[i] = k.X_TB[static_cast<std::size_t>(b)].p[i];
    for (int j = 0; j < 3; ++j) p.R_TB(i, j) = k.X_TB[static_cast<std::size_t>(b)].R(i, j);
  }
  return p;
}

}  // namespace fesarm
