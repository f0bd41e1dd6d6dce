#include "engine/pin_tree.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>  // cross()

namespace fesarm {
namespace {

Eigen::Matrix3d to_eigen(const S::Rotation& R) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[i][j];
  return m;
}

Eigen::Vector3d to_eigen(const S::Vec3& v) { return {v[0], v[1], v[2]}; }

// udot from Simbody for the same inputs (the reference for the check).
void simbody_accelerations(const S::MultibodySystem& system, const S::SimbodyMatterSubsystem& matter,
                           S::State& s, const S::Vector& tau, S::Vector& udot) {
  system.realize(s, S::Stage::Dynamics);
  S::Vector f = system.getMobilityForces(s, S::Stage::Dynamics) + tau;
  S::Vector_<S::SpatialVec> A_GB;
  matter.calcAccelerationIgnoringConstraints(s, f, system.getRigidBodyForces(s, S::Stage::Dynamics),
                                             udot, A_GB);
}

}  // namespace

std::optional<PinTree> extract_pin_tree(const S::MultibodySystem& system,
                                        const S::SimbodyMatterSubsystem& matter,
                                        const S::State& model_state, bool ignore_constraints) {
  const int nb = matter.getNumBodies() - 1;  // without ground
  if (nb < 1 || nb > PinTree::kMaxBodies || (matter.getNumConstraints() != 0 && !ignore_constraints))
    return std::nullopt;
  if (model_state.getNQ() != nb || model_state.getNU() != nb) return std::nullopt;
  PinTree tree;
  tree.bodies.resize(static_cast<std::size_t>(nb));
  for (int b = 0; b < nb; ++b) {
    const S::MobilizedBody& mb = matter.getMobilizedBody(S::MobilizedBodyIndex(b + 1));
    if (!S::MobilizedBody::Pin::isInstanceOf(mb)) return std::nullopt;
    PinTree::Body& body = tree.bodies[static_cast<std::size_t>(b)];
    body.parent = static_cast<int>(mb.getParentMobilizedBody().getMobilizedBodyIndex()) - 1;
    if (body.parent >= b) return std::nullopt;  // Simbody orders parents first
    const S::Transform& X_PF = mb.getDefaultInboardFrame();
    const S::Transform X_MB = ~mb.getDefaultOutboardFrame();
    body.R_PF = to_eigen(X_PF.R());
    body.p_PFo_m = to_eigen(X_PF.p());
    body.R_MB = to_eigen(X_MB.R());
    body.p_MBo_m = to_eigen(X_MB.p());
    const S::MassProperties& mp = mb.getDefaultMassProperties();
    body.mass_kg = mp.getMass();
    body.p_BBcm_m = to_eigen(mp.getMassCenter());
    const S::Inertia I = mp.calcCentralInertia();
    const S::Vec3 d = I.getMoments(), o = I.getProducts();  // (xx, yy, zz), (xy, xz, yz)
    body.I_Bcm_B_kgm2 << d[0], o[0], o[1], o[0], d[1], o[2], o[1], o[2], d[2];
    body.R_PF_is_identity = body.R_PF == Eigen::Matrix3d::Identity();
    body.R_MB_is_identity = body.R_MB == Eigen::Matrix3d::Identity();
    body.q_index = mb.getFirstQIndex(model_state);
    body.u_index = mb.getFirstUIndex(model_state);
  }

  // Gravity: Simbody applies uniform gravity as m*g at each centre of mass;
  // read g off the heaviest body at the default state. Anything else the
  // force subsystem does is caught by the check below.
  S::State s = model_state;
  system.realize(s, S::Stage::Dynamics);
  int heaviest = 0;
  for (int b = 1; b < nb; ++b)
    if (tree.bodies[static_cast<std::size_t>(b)].mass_kg > tree.bodies[static_cast<std::size_t>(heaviest)].mass_kg)
      heaviest = b;
  const double m = tree.bodies[static_cast<std::size_t>(heaviest)].mass_kg;
  if (!(m > 0.0)) return std::nullopt;
  const S::SpatialVec& F = system.getRigidBodyForces(s, S::Stage::Dynamics)[heaviest + 1];
  tree.gravity_G_mps2 = to_eigen(F[1]) / m;

  // The check: random states and generalized forces, fixed seed.
  PinTreeData data;
  S::Vector tau(nb), udot_simbody(nb);
  double q[PinTree::kMaxBodies], u[PinTree::kMaxBodies], t[PinTree::kMaxBodies],
      udot[PinTree::kMaxBodies];
  unsigned long long seed = 0x9e3779b97f4a7c15ull;
  auto uniform = [&seed](double lo, double hi) {  // splitmix64
    seed += 0x9e3779b97f4a7c15ull;
    unsigned long long z = seed;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
  };
  for (int trial = 0; trial < 5; ++trial) {
    for (int i = 0; i < nb; ++i) {
      q[i] = uniform(-3.0, 3.0);
      u[i] = uniform(-5.0, 5.0);
      t[i] = uniform(-10.0, 10.0);
      s.updQ()[i] = q[i];
      s.updU()[i] = u[i];
      tau[i] = t[i];
    }
    simbody_accelerations(system, matter, s, tau, udot_simbody);
    pin_tree_accelerations(tree, data, q, u, t, udot);
    double scale = 1.0;
    for (int i = 0; i < nb; ++i) scale = std::max(scale, std::abs(udot_simbody[i]));
    for (int i = 0; i < nb; ++i)
      if (!(std::abs(udot[i] - udot_simbody[i]) <= 1e-9 * scale)) return std::nullopt;
  }
  return tree;
}

namespace {
void outward_pass(const PinTree& tree, PinTreeData& data, const double* q, const double* u, const double* udot);

// M and h of NB bodies with compile-time sizes (the planar arm: NB = 2),
// the same sums as the run-time-size code below, in the same order.
template <int NB>
void mass_matrix_and_bias_fixed(const PinTree& tree, PinTreeData& data, Eigen::Matrix<double, NB, NB>& M,
                                Eigen::Matrix<double, NB, 1>& h) {
  M.setZero();
  h.setZero();
  for (int b = 0; b < NB; ++b) {
    const PinTree::Body& body = tree.bodies[static_cast<std::size_t>(b)];
    const PinTreeData::BodyKinematics& k = data.body[b];
    Eigen::Matrix<double, 3, NB> Jv = Eigen::Matrix<double, 3, NB>::Zero(), Jw = Eigen::Matrix<double, 3, NB>::Zero();
    for (int j = b; j >= 0; j = tree.bodies[static_cast<std::size_t>(j)].parent) {
      const int c = tree.bodies[static_cast<std::size_t>(j)].u_index;
      Jw.col(c) = data.body[j].axis_G;
      Jv.col(c) = data.body[j].axis_G.cross(k.p_GBcm_m - data.body[j].p_GJo_m);
    }
    const Eigen::Vector3d Iw = k.I_Bcm_G * k.w_GB;
    const Eigen::Matrix<double, 3, NB> IJw = k.I_Bcm_G * Jw;
    M.noalias() += body.mass_kg * (Jv.transpose() * Jv);
    M.noalias() += Jw.transpose() * IJw;
    h.noalias() += Jv.transpose() * (body.mass_kg * (k.a0_GBcm - tree.gravity_G_mps2));
    h.noalias() += Jw.transpose() * (k.I_Bcm_G * k.alpha0_GB + k.w_GB.cross(Iw));
  }
}

// pin_tree_accelerations for NB bodies (fixed sizes; data.M and data.h are
// filled as by the run-time-size path).
template <int NB>
void accelerations_fixed(const PinTree& tree, PinTreeData& data, const double* q, const double* u,
                         const double* tau, double* udot) {
  outward_pass(tree, data, q, u, nullptr);
  Eigen::Matrix<double, NB, NB> M;
  Eigen::Matrix<double, NB, 1> h;
  mass_matrix_and_bias_fixed<NB>(tree, data, M, h);
  for (int i = 0; i < NB; ++i) h[i] = tau[i] - h[i];
  data.M = M;  // as the run-time path leaves them: M and tau - h
  data.h = h;
  const Eigen::LLT<Eigen::Matrix<double, NB, NB>> llt(M);
  const Eigen::Matrix<double, NB, 1> x = llt.solve(h);
  for (int i = 0; i < NB; ++i) udot[i] = x[i];
}
}  // namespace

void pin_tree_accelerations(const PinTree& tree, PinTreeData& data, const double* q,
                            const double* u, const double* tau, double* udot) {
  const int nb = static_cast<int>(tree.bodies.size());
  if (nb == 2) return accelerations_fixed<2>(tree, data, q, u, tau, udot);  // the planar arm
  pin_tree_mass_matrix_and_bias(tree, data, q, u);
  for (int i = 0; i < nb; ++i) data.h[i] = tau[i] - data.h[i];
  const Eigen::LLT<PinTreeData::Mat> llt(data.M);
  const PinTreeData::Vec x = llt.solve(data.h);
  for (int i = 0; i < nb; ++i) udot[i] = x[i];
}

namespace {
// Outward pass: poses, velocities, and the accelerations at u̇ = udot
// (null: u̇ = 0, the bias terms alone).
void outward_pass(const PinTree& tree, PinTreeData& data, const double* q, const double* u, const double* udot) {
  const int nb = static_cast<int>(tree.bodies.size());
  for (int b = 0; b < nb; ++b) {
    const PinTree::Body& body = tree.bodies[static_cast<std::size_t>(b)];
    PinTreeData::BodyKinematics& k = data.body[b];
    Eigen::Matrix3d R_GP = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_GPo = Eigen::Vector3d::Zero(), w_GP = Eigen::Vector3d::Zero(),
                    alpha0_GP = Eigen::Vector3d::Zero();
    Eigen::Vector3d a0_Jo = Eigen::Vector3d::Zero();
    const double qb = q[body.q_index], ub = u[body.u_index];
    if (body.parent >= 0) {
      const PinTreeData::BodyKinematics& p = data.body[body.parent];
      R_GP = p.R_GB;
      p_GPo = p.p_GBcm_m - p.R_GB * tree.bodies[static_cast<std::size_t>(body.parent)].p_BBcm_m;
      w_GP = p.w_GB;
      alpha0_GP = p.alpha0_GB;
    }
    const Eigen::Matrix3d R_GF = body.R_PF_is_identity ? R_GP : Eigen::Matrix3d(R_GP * body.R_PF);
    k.p_GJo_m = p_GPo + R_GP * body.p_PFo_m;
    k.axis_G = R_GF.col(2);
    if (body.parent >= 0) {
      // The joint origin J is fixed on the parent: rigid-body transport
      // from the parent's centre of mass.
      const PinTreeData::BodyKinematics& p = data.body[body.parent];
      const Eigen::Vector3d r = k.p_GJo_m - p.p_GBcm_m;
      a0_Jo = p.a0_GBcm + alpha0_GP.cross(r) + w_GP.cross(w_GP.cross(r));
    }
    // R_GM = R_GF Rz(q): only the first two columns turn.
    const double c = std::cos(qb), s = std::sin(qb);
    Eigen::Matrix3d R_GM;
    R_GM.col(0) = c * R_GF.col(0) + s * R_GF.col(1);
    R_GM.col(1) = c * R_GF.col(1) - s * R_GF.col(0);
    R_GM.col(2) = R_GF.col(2);
    if (body.R_MB_is_identity)
      k.R_GB = R_GM;
    else
      k.R_GB = R_GM * body.R_MB;
    const Eigen::Vector3d p_GBo = k.p_GJo_m + R_GM * body.p_MBo_m;
    k.p_GBcm_m = p_GBo + k.R_GB * body.p_BBcm_m;
    k.I_Bcm_G = k.R_GB * body.I_Bcm_B_kgm2 * k.R_GB.transpose();
    k.w_GB = w_GP + k.axis_G * ub;
    k.alpha0_GB = alpha0_GP + w_GP.cross(k.axis_G * ub);
    if (udot) k.alpha0_GB += k.axis_G * udot[body.u_index];
    const Eigen::Vector3d r = k.p_GBcm_m - k.p_GJo_m;
    k.a0_GBcm = a0_Jo + k.alpha0_GB.cross(r) + k.w_GB.cross(k.w_GB.cross(r));
  }
}
}  // namespace

void pin_tree_mass_matrix_and_bias(const PinTree& tree, PinTreeData& data, const double* q, const double* u) {
  const int nb = static_cast<int>(tree.bodies.size());
  outward_pass(tree, data, q, u, nullptr);
  // M = sum_b m Jv^T Jv + Jw^T I Jw,  h = sum_b Jv^T m (a0 - g) + Jw^T (I alpha0 + w x I w).
  data.M.setZero(nb, nb);
  data.h.setZero(nb);
  data.Jv.resize(3, nb);
  data.Jw.resize(3, nb);
  for (int b = 0; b < nb; ++b) {
    const PinTree::Body& body = tree.bodies[static_cast<std::size_t>(b)];
    const PinTreeData::BodyKinematics& k = data.body[b];
    data.Jv.setZero();
    data.Jw.setZero();
    for (int j = b; j >= 0; j = tree.bodies[static_cast<std::size_t>(j)].parent) {
      const int c = tree.bodies[static_cast<std::size_t>(j)].u_index;
      data.Jw.col(c) = data.body[j].axis_G;
      data.Jv.col(c) = data.body[j].axis_G.cross(k.p_GBcm_m - data.body[j].p_GJo_m);
    }
    const Eigen::Vector3d Iw = k.I_Bcm_G * k.w_GB;
    data.M.noalias() += body.mass_kg * data.Jv.transpose() * data.Jv;
    data.M.noalias() += data.Jw.transpose() * k.I_Bcm_G * data.Jw;
    data.h.noalias() += data.Jv.transpose() * (body.mass_kg * (k.a0_GBcm - tree.gravity_G_mps2));
    data.h.noalias() += data.Jw.transpose() * (k.I_Bcm_G * k.alpha0_GB + k.w_GB.cross(Iw));
  }
}

void pin_tree_reduced_mass_matrix_and_bias(const PinTree& tree, PinTreeData& data, const double* q,
                                           const double* u, const Eigen::MatrixXd& N,
                                           const Eigen::VectorXd& Ndot_cdot) {
  const int nb = static_cast<int>(tree.bodies.size()), nc = static_cast<int>(N.cols());
  outward_pass(tree, data, q, u, Ndot_cdot.data());
  // B = sum_b m (Jv N)^T (Jv N) + (Jw N)^T I (Jw N),
  // b = sum_b (Jv N)^T m (a - g) + (Jw N)^T (I alpha + w x I w)  at u̇ = Ṅċ.
  data.B.setZero(nc, nc);
  data.b.setZero(nc);
  Eigen::Vector3d JvN[PinTree::kMaxBodies], JwN[PinTree::kMaxBodies], IJwN[PinTree::kMaxBodies];
  for (int b = 0; b < nb; ++b) {
    const PinTree::Body& body = tree.bodies[static_cast<std::size_t>(b)];
    const PinTreeData::BodyKinematics& k = data.body[b];
    for (int a = 0; a < nc; ++a) JvN[a].setZero(), JwN[a].setZero();
    for (int j = b; j >= 0; j = tree.bodies[static_cast<std::size_t>(j)].parent) {
      const int c = tree.bodies[static_cast<std::size_t>(j)].u_index;
      const Eigen::Vector3d& axis = data.body[j].axis_G;
      const Eigen::Vector3d jv = axis.cross(k.p_GBcm_m - data.body[j].p_GJo_m);
      for (int a = 0; a < nc; ++a) {
        const double n = N(c, a);
        if (n == 0.0) continue;
        JvN[a] += n * jv;
        JwN[a] += n * axis;
      }
    }
    const Eigen::Vector3d f = body.mass_kg * (k.a0_GBcm - tree.gravity_G_mps2);
    const Eigen::Vector3d Iw = k.I_Bcm_G * k.w_GB;
    const Eigen::Vector3d torque = k.I_Bcm_G * k.alpha0_GB + k.w_GB.cross(Iw);
    for (int a = 0; a < nc; ++a) {
      IJwN[a] = k.I_Bcm_G * JwN[a];
      data.b[a] += JvN[a].dot(f) + JwN[a].dot(torque);
      for (int c = 0; c <= a; ++c) {
        const double m = body.mass_kg * JvN[a].dot(JvN[c]) + JwN[a].dot(IJwN[c]);
        data.B(a, c) += m;
        if (c != a) data.B(c, a) += m;
      }
    }
  }
}

}  // namespace fesarm
