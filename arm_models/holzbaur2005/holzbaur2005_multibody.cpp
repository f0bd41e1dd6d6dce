// The Simbody system of the Holzbaur arm for the engine: the three massive
// segments (humerus, ulna, hand) with Winter's inertias, each on a custom
// mobilizer whose X_FM(q) is the composition of the file's joint chain
// between the two segments (girdle couplings included). H and HDot come from
// the exact first/second derivatives of that chain (forward-mode AD).
#include <stdexcept>
#include <type_traits>

#include "arm_models/holzbaur2005/arm_eval.h"
#include "arm_models/holzbaur2005/holzbaur2005_arm.h"
#include "muscles/muscle_registry.h"

namespace fesarm {

using holz::D1;
using holz::D2;

namespace {

S::Vec3 v3(const holz::V3<double>& v) { return S::Vec3(v[0], v[1], v[2]); }

class ArmChainMobilizer final : public S::MobilizedBody::Custom::Implementation {
 public:
  ArmChainMobilizer(S::SimbodyMatterSubsystem& matter, std::shared_ptr<const HolzbaurArm> arm, int parent_body,
                    int child_body, std::vector<int> dofs)
      : Implementation(matter, static_cast<int>(dofs.size()), static_cast<int>(dofs.size()), 0),
        arm_(std::move(arm)), parent_(parent_body), child_(child_body), dofs_(std::move(dofs)) {
    // The bodies X_TP and X_TC need: the child and its ancestors (the parent
    // is one), in the evaluation order; the same operations as the whole list.
    const OsimModel& m = arm_->osim();
    std::vector<char> chain(m.bodies.size(), 0);
    for (int b = child_; b > 0; b = m.bodies[static_cast<std::size_t>(b)].joint.parent) chain[static_cast<std::size_t>(b)] = 1;
    if (parent_ > 0 && !chain[static_cast<std::size_t>(parent_)])
      throw std::logic_error("ArmChainMobilizer: the parent body is not an ancestor of the child");
    for (int b : arm_->body_order(false)) if (chain[static_cast<std::size_t>(b)]) chain_bodies_.push_back(b);
  }

  Implementation* clone() const override { return new ArmChainMobilizer(*this); }

  S::Transform calcMobilizerTransformFromQ(const S::State&, int nq, const S::Real* q) const override {
    double qf[kHolzbaurDofs] = {0, 0, 0, 0, 0};
    for (int l = 0; l < nq; ++l) qf[dofs_[l]] = q[l];
    const holz::Xform<double> X = relative<double>(qf);
    S::Mat33 R;
    for (int i = 0; i < 3; ++i) for (int j = 0; j < 3; ++j) R(i, j) = X.R(i, j);
    return S::Transform(S::Rotation(R, true), S::Vec3(X.p[0], X.p[1], X.p[2]));
  }

  S::SpatialVec multiplyByHMatrix(const S::State& s, int nu, const S::Real* u) const override {
    S::Vec3 w[kHolzbaurDofs], v[kHolzbaurDofs];
    columns(s, w, v);
    S::SpatialVec V(S::Vec3(0), S::Vec3(0));
    for (int l = 0; l < nu; ++l) { V[0] += w[l] * u[l]; V[1] += v[l] * u[l]; }
    return V;
  }
  void multiplyByHTranspose(const S::State& s, const S::SpatialVec& F, int nu, S::Real* f) const override {
    S::Vec3 w[kHolzbaurDofs], v[kHolzbaurDofs];
    columns(s, w, v);
    for (int l = 0; l < nu; ++l) f[l] = S::dot(w[l], F[0]) + S::dot(v[l], F[1]);
  }
  S::SpatialVec multiplyByHDotMatrix(const S::State& s, int nu, const S::Real* u) const override {
    S::Vec3 w[kHolzbaurDofs], v[kHolzbaurDofs];
    hdot_columns(s, w, v);
    S::SpatialVec A(S::Vec3(0), S::Vec3(0));
    for (int l = 0; l < nu; ++l) { A[0] += w[l] * u[l]; A[1] += v[l] * u[l]; }
    return A;
  }
  void multiplyByHDotTranspose(const S::State& s, const S::SpatialVec& F, int nu, S::Real* f) const override {
    S::Vec3 w[kHolzbaurDofs], v[kHolzbaurDofs];
    hdot_columns(s, w, v);
    for (int l = 0; l < nu; ++l) f[l] = S::dot(w[l], F[0]) + S::dot(v[l], F[1]);
  }

 private:
  template <class T>
  holz::Xform<T> relative(const T* q) const {
    holz::Kinematics<T> k;
    holz::eval_kinematics(*arm_, q, k, false, &chain_bodies_);
    return k.X_TB[static_cast<std::size_t>(parent_)].inverse() * k.X_TB[static_cast<std::size_t>(child_)];
  }
  // The dual numbers carry one slot per dof of this mobilizer (slot l =
  // coordinate dofs_[l]); the other coordinates enter as constants (0).
  // Forward-mode slots never mix, so every value and derivative has the bits
  // of the former 5-slot evaluation, at 1-3 slots' cost (issue 26).
  template <int N>
  using Link1 = Dual<double, N>;
  template <int N>
  using Link2 = Dual<Dual<double, N>, N>;
  template <int N>
  void seed_link(const S::Vector& q, Link1<N>* qd) const {
    for (int c = 0; c < kHolzbaurDofs; ++c) qd[c] = Link1<N>(0.0);
    for (int l = 0; l < N; ++l) qd[dofs_[l]] = Link1<N>::variable(q[l], l);
  }
  template <int N>
  void seed_link(const S::Vector& q, Link2<N>* qd) const {
    for (int c = 0; c < kHolzbaurDofs; ++c) qd[c] = Link2<N>(0.0);
    for (int l = 0; l < N; ++l) qd[dofs_[l]] = Link2<N>::variable(Link1<N>::variable(q[l], l), l);
  }
  // Calls f.template operator()<N>() with N = the number of dofs (1..5).
  template <class F>
  void with_width(F&& f) const {
    switch (dofs_.size()) {
      case 1: f(std::integral_constant<int, 1>()); break;
      case 2: f(std::integral_constant<int, 2>()); break;
      case 3: f(std::integral_constant<int, 3>()); break;
      case 4: f(std::integral_constant<int, 4>()); break;
      case 5: f(std::integral_constant<int, 5>()); break;
      default: throw std::logic_error("ArmChainMobilizer: 1 to 5 dofs");
    }
  }
  // H columns: omega_l = vee(dR/dq_l R^T), v_l = dp/dq_l (in F = parent frame).
  void columns(const S::State& s, S::Vec3* w, S::Vec3* v) const {
    with_width([&](auto width) {
      constexpr int N = decltype(width)::value;
      Link1<N> qd[kHolzbaurDofs];
      seed_link<N>(getQ(s), qd);
      const holz::Xform<Link1<N>> X = relative<Link1<N>>(qd);
      for (int l = 0; l < N; ++l) {
        S::Mat33 W(0);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int m = 0; m < 3; ++m) W(i, j) += X.R(i, m).d[l] * X.R(j, m).v;
        w[l] = S::Vec3(W(2, 1), W(0, 2), W(1, 0));
        v[l] = S::Vec3(X.p[0].d[l], X.p[1].d[l], X.p[2].d[l]);
      }
    });
  }
  // HDot columns: sum_k dH_l/dq_k * u_k with the state's u.
  void hdot_columns(const S::State& s, S::Vec3* w, S::Vec3* v) const {
    with_width([&](auto width) {
      constexpr int N = decltype(width)::value;
      const S::Vector& us = getU(s);
      Link2<N> qd[kHolzbaurDofs];
      seed_link<N>(getQ(s), qd);
      const holz::Xform<Link2<N>> X = relative<Link2<N>>(qd);
      for (int l = 0; l < N; ++l) {
        S::Mat33 W(0);
        S::Vec3 a(0);
        for (int kk = 0; kk < N; ++kk) {
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
              for (int m = 0; m < 3; ++m)
                W(i, j) += (X.R(i, m).d[l].d[kk] * X.R(j, m).v.v + X.R(i, m).d[l].v * X.R(j, m).d[kk].v) * us[kk];
            a[i] += X.p[i].d[l].d[kk] * us[kk];
          }
        }
        w[l] = S::Vec3(W(2, 1), W(0, 2), W(1, 0));
        v[l] = a;
      }
    });
  }

  std::shared_ptr<const HolzbaurArm> arm_;
  int parent_, child_;
  std::vector<int> dofs_;
  std::vector<int> chain_bodies_;  // bodies relative() evaluates
};

}  // namespace

ModelSpec make_holzbaur2005_spec(std::shared_ptr<const HolzbaurArm> arm, const MuscleRegistry& registry,
                                 const std::string& muscle_model,
                                 const std::map<std::string, double>& muscle_constants) {
  if (!arm) throw std::invalid_argument("make_holzbaur2005_spec: no arm");
  ModelSpec spec;
  spec.name = "holzbaur2005";
  spec.coordinate_names = arm->coordinate_names();
  // Simbody tree: ground(thorax) -> humerus -> ulna -> hand; each mobilizer
  // takes the free coordinates its chain adds.
  struct Link { int parent_body, body; std::vector<int> dofs; HolzbaurSegment seg; };
  std::vector<Link> links;
  unsigned covered = 0;
  int parent = 0;
  for (const HolzbaurSegment& s : arm->segments()) {
    const unsigned dep = arm->body_dependence()[static_cast<std::size_t>(s.body)];
    const unsigned own = dep & ~covered;
    if ((dep & covered) != arm->body_dependence()[static_cast<std::size_t>(parent)])
      throw std::invalid_argument("holzbaur2005: segment '" + s.name + "' depends on a coordinate of a non-parent chain");
    Link l{parent, s.body, {}, s};
    for (int j = 0; j < kHolzbaurDofs; ++j) if (own & (1u << j)) l.dofs.push_back(j);
    covered |= own;
    links.push_back(l);
    parent = s.body;
  }
  if (covered != (1u << kHolzbaurDofs) - 1u) throw std::invalid_argument("holzbaur2005: not every coordinate moves a segment");
  // The Simbody q order must be the coordinate order: mobilizers in order, dofs ascending.
  {
    int expect = 0;
    for (const Link& l : links) for (int d : l.dofs) if (d != expect++) throw std::invalid_argument("holzbaur2005: coordinate order mismatch");
  }
  const double g = arm->options().gravity_mps2;
  spec.add_multibody = [arm, links, g](S::SimbodyMatterSubsystem& matter, S::GeneralForceSubsystem& forces) {
    S::MobilizedBody parent_mb = matter.Ground();
    for (const Link& l : links) {
      const HolzbaurSegment& s = l.seg;
      const S::Vec3 c = v3(s.p_BCm), a = v3(s.axis_B);
      // Inertia about the CoM: transverse It (1 - a a^T) + longitudinal Il a a^T.
      S::Mat33 Ic = s.inertia_transverse_kgm2 * (S::Mat33(1) - a * ~a) + s.inertia_longitudinal_kgm2 * (a * ~a);
      // Shift to the body origin: I_o = I_c + m (|c|^2 1 - c c^T).
      S::Mat33 Io = Ic + s.mass_kg * ((~c * c) * S::Mat33(1) - c * ~c);
      S::Body::Rigid info(S::MassProperties(s.mass_kg, c, S::Inertia(Io)));
      if (l.dofs.empty()) {
        parent_mb = S::MobilizedBody::Weld(parent_mb, info);
      } else {
        parent_mb = S::MobilizedBody::Custom(
            parent_mb, new ArmChainMobilizer(matter, arm, l.parent_body, l.body, l.dofs), info);
      }
    }
    S::Force::Gravity(forces, matter, -S::YAxis, g);
  };
  for (int i = 0; i < arm->num_muscles(); ++i) {
    const HolzbaurMuscle& mu = arm->muscle(i);
    MuscleParameters p;
    p.name = mu.name;
    p.max_isometric_force_N = mu.max_isometric_force_N;
    p.optimal_fibre_length_m = mu.optimal_fibre_length_m;
    p.tendon_slack_length_m = mu.tendon_slack_length_m;
    spec.muscles.push_back({registry.make(muscle_model, p, muscle_constants), std::make_unique<HolzbaurMusclePath>(arm, i)});
  }
  spec.path_set = std::make_shared<HolzbaurPathSet>(arm);  // one kinematics pass for the 16 paths
  spec.parameters = arm->parameters();
  return spec;
}

}  // namespace fesarm
