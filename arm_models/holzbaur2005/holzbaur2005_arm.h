#pragma once
// The 5-DoF Holzbaur 2005 arm (Stanford VA upper-limb model) built from its
// .osim file: kinematics of the file's joint tree with the girdle coupled to
// shoulder_elv, muscle paths with OpenSim's semantics, Winter's inertias.
// Immutable once built (HolzbaurArm); per-evaluation scratch lives in
// HolzbaurData. Free coordinates (in this order, the arm's q):
//   elv_angle, shoulder_elv, shoulder_rot, elbow_flexion, pro_sup   (rad)
// Every other coordinate is coupled (CoordinateCouplerConstraint) or fixed at
// its default value (wrist: deviation = flexion = 0; fingers, thumb).
// Frames: T = thorax = ground (X anterior, Y up, Z right/lateral).
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "arm_models/holzbaur2005/kinematics.h"
#include "arm_models/holzbaur2005/osim_model.h"
#include "arm_models/holzbaur2005/wrap_memory.h"
#include "engine/model.h"

namespace fesarm {

constexpr int kHolzbaurDofs = 5;

// The 16 muscles stimulated by Liao et al.'s FES neuroprosthesis.
const std::vector<std::string>& liao_fes_muscles();

// Winter (2009) Table 4.1 segment data: mass fraction of body mass, CoM from
// the proximal joint as a fraction of segment length, radius of gyration
// about the CoM as a fraction of segment length.
struct WinterSegment {
  double mass_fraction, com_fraction, gyration_fraction;
};

struct HolzbaurArmOptions {
  std::string osim_path;                          // the .osim file
  std::vector<std::string> muscles = liao_fes_muscles();  // empty = every muscle of the file
  double fes_force_scale = 0.5;                   // x F0 for liao_fes_muscles() (Liao: 50 %)
  double body_mass_kg = 70.0;                     // choice (Winter's tables scale with it)
  double body_height_m = 1.75;                    // choice; used only if lengths_from_height
  bool lengths_from_height = false;               // false: segment lengths from the model's joint centres
  WinterSegment upper_arm{0.028, 0.436, 0.322};
  WinterSegment forearm{0.016, 0.430, 0.303};
  WinterSegment hand{0.006, 0.506, 0.297};
  double longitudinal_gyration_fraction = 0.10;   // choice: about the segment's long axis (x L)
  double gravity_mps2 = 9.80665;                  // along -Y of the thorax
  // OpenSim's "previous wrap" memory (wrap_memory.h; issue 22): where the
  // stateless wrap rules leave a choice of branch, keep the previous
  // evaluation's (held in HolzbaurData::wrap_memory). Off: every path is a
  // function of the posture alone (exact derivatives, bit-identical resumable
  // studies). On: results depend on the order of evaluation; only for
  // reproducing OpenSim tables computed posture after posture.
  bool previous_wrap_memory = false;
};

struct HolzbaurMuscle {
  std::string name;
  double max_isometric_force_N = 0;   // after scaling
  double file_max_isometric_force_N = 0;
  double optimal_fibre_length_m = 0, tendon_slack_length_m = 0, pennation_angle_rad = 0;
  int osim_index = -1;                // into OsimModel::muscles
};

// A rigid massive segment of the arm (for gravity and the Simbody system).
struct HolzbaurSegment {
  std::string name;                   // upper_arm, forearm, hand
  int body = -1;                      // osim body carrying it
  double mass_kg = 0, length_m = 0;
  holz::V3<double> p_BCm;             // CoM in the body frame
  holz::V3<double> axis_B;            // unit long axis (proximal -> distal) in the body frame
  double inertia_transverse_kgm2 = 0, inertia_longitudinal_kgm2 = 0;  // about the CoM
};

class HolzbaurArm {
 public:
  // Throws OsimError (file content) or std::invalid_argument (options).
  static std::shared_ptr<const HolzbaurArm> load(const HolzbaurArmOptions& options);

  const OsimModel& osim() const { return osim_; }
  const HolzbaurArmOptions& options() const { return options_; }
  const std::vector<std::string>& coordinate_names() const { return free_names_; }
  const std::array<double, kHolzbaurDofs>& range_min() const { return range_min_; }
  const std::array<double, kHolzbaurDofs>& range_max() const { return range_max_; }
  int num_muscles() const { return static_cast<int>(muscles_.size()); }
  const HolzbaurMuscle& muscle(int i) const { return muscles_[static_cast<std::size_t>(i)]; }
  int muscle_index(const std::string& name) const;  // -1 if absent
  const std::vector<HolzbaurSegment>& segments() const { return segments_; }
  // Endpoint: the 5th MCP joint centre (5proxph origin at pro_sup = 0)
  // projected onto the pronation/supination axis, fixed in the ulna.
  int endpoint_body() const { return endpoint_body_; }
  const holz::V3<double>& endpoint_in_body() const { return p_UE_; }
  // Palm normal (palmar side) fixed in the hand body (capitate).
  int hand_body() const { return hand_body_; }
  const holz::V3<double>& palm_normal_in_hand() const { return n_palm_H_; }
  // Warnings produced while loading (ignored content, choices).
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Every effective parameter (for records).
  std::map<std::string, double> parameters() const;

  // Kinematic structure (used by the evaluation templates).
  struct Coord {  // how a file coordinate gets its value
    int free = -1;                 // index in q, or -1
    const OsimFunction* fn = nullptr;  // coupled: value = fn(value of indep)
    int indep = -1;
    double fixed = 0.0;
  };
  const std::vector<Coord>& coords() const { return coords_; }
  // Coordinates / bodies to evaluate, dependencies first: every one needed by
  // the arm (full) or only those the muscle paths and statics need (hot).
  const std::vector<int>& coord_order(bool full = true) const { return full ? coord_order_ : hot_coord_order_; }
  const std::vector<int>& body_order(bool full = true) const { return full ? body_order_ : hot_body_order_; }
  // Joints whose transform does not depend on q: X_PB precomputed.
  bool constant_joint(int body) const { return constant_joint_[static_cast<std::size_t>(body)] != 0; }
  const holz::Xform<double>& constant_X_PB(int body) const { return X_PB_const_[static_cast<std::size_t>(body)]; }
  const std::vector<holz::Xform<double>>& X_MB() const { return X_MB_; }  // inverse of each joint's X_BM
  // Set of free coordinates (bit mask) each body's pose relative to the thorax depends on.
  const std::vector<unsigned>& body_dependence() const { return body_dep_; }

 private:
  HolzbaurArm() = default;
  OsimModel osim_;
  HolzbaurArmOptions options_;
  std::vector<std::string> free_names_;
  std::array<double, kHolzbaurDofs> range_min_{}, range_max_{};
  std::vector<HolzbaurMuscle> muscles_;
  std::vector<HolzbaurSegment> segments_;
  std::vector<Coord> coords_;
  std::vector<int> coord_order_, body_order_, hot_coord_order_, hot_body_order_;
  std::vector<char> constant_joint_;
  std::vector<holz::Xform<double>> X_PB_const_;
  std::vector<holz::Xform<double>> X_MB_;
  std::vector<unsigned> body_dep_;
  int endpoint_body_ = -1, hand_body_ = -1;
  holz::V3<double> p_UE_, n_palm_H_;
  std::vector<std::string> warnings_;
};

// Mutable scratch for evaluations (one per thread).
struct HolzbaurData {
  Eigen::VectorXd q;                 // last evaluated posture
  Eigen::VectorXd length_m;          // per muscle
  Eigen::MatrixXd moment_arm_m;      // muscles x 5, r = -dL/dq
  Eigen::VectorXd gravity_torque_Nm; // -dV/dq (compute_muscle_geometry_and_gravity)
  // Per muscle: wrap objects engaged at the last evaluation (bit i = i-th PathWrap).
  std::vector<unsigned> wraps_engaged;
  // Branches of the last evaluation (used only with
  // HolzbaurArmOptions::previous_wrap_memory; reset_wrap_memory forgets them).
  holz::WrapMemory wrap_memory;
  // Kinematics scratch of compute_muscle_geometry* (first derivatives) and of
  // muscle_lengths_m (values): reused, so a call allocates nothing.
  holz::Kinematics<Dual<double, kHolzbaurDofs>> kinematics_d1;
  holz::Kinematics<double> kinematics;
};
HolzbaurData make_holzbaur_data(const HolzbaurArm& arm);
void reset_wrap_memory(HolzbaurData& data);

// The osim path of the shipped model file (CMake passes the source dir).
std::string holzbaur2005_default_osim_path();

// Engine integration: the multibody (Simbody: humerus, ulna, hand with
// Winter's inertias; custom mobilizers reproduce the file's kinematics) and
// muscles (paths = HolzbaurMusclePath) for fesarm::build_model().
// muscle_model: a name registered in the MuscleRegistry (e.g. "mclean2003").
class MuscleRegistry;
// muscle_constants: overrides of the muscle model's constants (registry).
ModelSpec make_holzbaur2005_spec(std::shared_ptr<const HolzbaurArm> arm, const MuscleRegistry& registry,
                                 const std::string& muscle_model = "mclean2003",
                                 const std::map<std::string, double>& muscle_constants = {});

// fesarm::MusclePath for one muscle of the arm (q = the 5 free coordinates).
class HolzbaurMusclePath final : public MusclePath {
 public:
  HolzbaurMusclePath(std::shared_ptr<const HolzbaurArm> arm, int muscle) : arm_(std::move(arm)), muscle_(muscle) {}
  void compute(const Eigen::VectorXd& q, double& length_m, double* moment_arms_m) const override;

 private:
  std::shared_ptr<const HolzbaurArm> arm_;
  int muscle_;
};

// fesarm::MusclePathSet of the arm's muscles: one kinematics pass (bodies,
// wrap-object frames) per posture for all of them, the results of
// HolzbaurMusclePath bit for bit (compute_stateless_muscle_geometry). The
// scratch (a HolzbaurData) keeps the last posture's results: a call at the
// same q (bit for bit; e.g. the finite-difference Jacobian's columns of the
// speeds and muscle states) copies them.
class HolzbaurPathSet final : public MusclePathSet {
 public:
  explicit HolzbaurPathSet(std::shared_ptr<const HolzbaurArm> arm) : arm_(std::move(arm)) {}
  int num_muscles() const override { return arm_->num_muscles(); }
  std::unique_ptr<PathScratch> make_scratch() const override;
  void compute(const Eigen::VectorXd& q, PathScratch& scratch, Eigen::VectorXd& length_m,
               Eigen::MatrixXd& moment_arm_m) const override;

 private:
  std::shared_ptr<const HolzbaurArm> arm_;
};

}  // namespace fesarm
