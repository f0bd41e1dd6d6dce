#pragma once
// A fast path for the forward dynamics of the simplest arms: a tree of pin
// (revolute) joints with no constraints, such as the planar Jagodnik 2010
// arm. Simbody still builds the arm; extract_pin_tree() reads the built tree
// (joint frames, mass properties, gravity) into this plain struct once, and
// pin_tree_accelerations() then solves M(q) udot = tau - h(q, u) without
// Simbody's realize(), which costs ~6 us per call even for two bodies
// (bench/RESULTS.md) against < 0.5 us here.
//
// Notation (Drake monogram): frame G is Simbody's ground (the thorax T of the
// arms), P a body's parent, F the joint frame fixed on P, M the joint frame
// fixed on the body B; a pin rotates M about the common z axis of F and M by
// the angle q. p_GBo = position of B's origin in G, R_GB = orientation of B
// in G, w_GB = angular velocity.
//
// The extraction is checked, not trusted: extract_pin_tree() compares its
// accelerations against Simbody's at several random states and returns
// nothing (so the engine keeps using Simbody) if they differ by more than
// 1e-9 relative, e.g. because the model has a force element other than
// uniform gravity.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Simbody.h>

namespace fesarm {

namespace S = SimTK;

struct PinTree {
  static constexpr int kMaxBodies = 8;  // larger trees use Simbody
  struct Body {
    int parent = -1;                     // index into bodies, -1 = ground
    Eigen::Matrix3d R_PF;                // joint frame F on the parent
    Eigen::Vector3d p_PFo_m;
    Eigen::Matrix3d R_MB;                // the body B from the joint frame M
    Eigen::Vector3d p_MBo_m;
    double mass_kg = 0.0;
    Eigen::Vector3d p_BBcm_m;            // centre of mass in B
    Eigen::Matrix3d I_Bcm_B_kgm2;        // central inertia, expressed in B
    int q_index = 0, u_index = 0;        // into Simbody's q and u
    bool R_PF_is_identity = false, R_MB_is_identity = false;  // exactly (skips the products)
  };
  std::vector<Body> bodies;              // parents before children
  Eigen::Vector3d gravity_G_mps2 = Eigen::Vector3d::Zero();
};

// Scratch of pin_tree_accelerations(); fixed maximum sizes, no heap.
struct PinTreeData {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, PinTree::kMaxBodies,
                            PinTree::kMaxBodies>;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, PinTree::kMaxBodies, 1>;
  struct BodyKinematics {
    Eigen::Matrix3d R_GB;
    Eigen::Vector3d p_GBcm_m, p_GJo_m;   // centre of mass, joint origin
    Eigen::Vector3d axis_G;              // pin axis (z of F) in G
    Eigen::Vector3d w_GB;                // angular velocity (M and h need no linear velocity)
    Eigen::Vector3d alpha0_GB, a0_GBcm;  // accelerations with udot = 0 (reduced form: udot = Ṅċ)
    Eigen::Matrix3d I_Bcm_G;             // central inertia in G
  };
  BodyKinematics body[PinTree::kMaxBodies];
  Mat M;             // mass matrix
  Vec h;             // velocity-product and gravity terms: M udot = tau - h
  Mat B;             // reduced mass matrix Nᵀ M N (pin_tree_reduced_mass_matrix_and_bias)
  Vec b;             // reduced bias Nᵀ (h + M Ṅċ)
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, PinTree::kMaxBodies> Jv, Jw;
};

// Reads a built, Model-stage-realized system. Returns nothing if any
// mobilizer is not a Pin, the tree has constraints or more than kMaxBodies
// bodies, or the check against Simbody fails.
// ignore_constraints: extract the tree of a constrained system too (its
// unconstrained dynamics; the check then compares with Simbody's
// accelerations ignoring the constraints), for reduced_dynamics.h.
std::optional<PinTree> extract_pin_tree(const S::MultibodySystem& system,
                                        const S::SimbodyMatterSubsystem& matter,
                                        const S::State& model_state, bool ignore_constraints = false);

// udot from q, u (Simbody's ordering, u = qdot for pins) and the applied
// generalized forces tau: M(q) udot = tau - h(q, u), with h the Coriolis,
// centrifugal and gravity terms (the recursive Newton-Euler relations of
// Featherstone 2008, ch. 5, written per body with Jacobians; for the planar
// arm this is eq. (1) of Jagodnik 2010).
void pin_tree_accelerations(const PinTree& tree, PinTreeData& data, const double* q,
                            const double* u, const double* tau, double* udot);
// The two parts of it: data.M = M(q) and data.h = h(q, u) (velocity-product
// and gravity terms, M udot = tau - h).
void pin_tree_mass_matrix_and_bias(const PinTree& tree, PinTreeData& data, const double* q, const double* u);
// The same in reduced coordinates c of a constrained tree (reduced_dynamics.h),
// u = N ċ, u̇ = N c̈ + Ṅċ: data.B = Nᵀ M N and data.b = Nᵀ (h + M Ṅċ), so that
// B c̈ = Nᵀ τ - b. Assembled per body from the coordinate Jacobians Jv N, Jw N
// and the outward pass at u̇ = Ṅċ (h + M Ṅċ is the inverse dynamics there),
// without the nu x nu M. N: nu x nc, Ndot_cdot: nu.
void pin_tree_reduced_mass_matrix_and_bias(const PinTree& tree, PinTreeData& data, const double* q,
                                           const double* u, const Eigen::MatrixXd& N,
                                           const Eigen::VectorXd& Ndot_cdot);

}  // namespace fesarm
