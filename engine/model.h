#pragma once
// The immutable fesarm model: a Simbody multibody system plus muscles (each a
// muscle model with a path) and joint friction. Built once by build_model()
// from a ModelSpec; never changed afterwards. All mutable quantities live in
// Data (data.h).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "engine/coordinate_map.h"
#include "engine/muscle_path.h"
#include "engine/pin_tree.h"
#include "muscles/muscle_model.h"

namespace fesarm {

namespace S = SimTK;

struct MuscleUnit {
  std::unique_ptr<const MuscleModel> muscle;
  std::unique_ptr<const MusclePath> path;
};

// Joint friction of one generalized speed, Coulomb level T = torque_Nm.
//  - tanh (default): regularised, tau = -T tanh(qdot/eps). A smooth model (no
//    stick-slip events); an arm under a torque below T creeps at
//    eps*atanh(tau/T) rad/s, negligible for eps = 1e-4 rad/s.
//  - stick_slip: true Coulomb friction with stiction (engine/stick_slip_friction.h):
//    a joint at rest stays exactly at rest while the torque needed to hold it
//    is at most T, and slides against -T sign(qdot) otherwise; the switches
//    are events located by the integrator's root finding (CVODE only).
enum class FrictionLaw { tanh, stick_slip };

struct JointFriction {
  double torque_Nm = 0.0;
  double smoothing_speed_radps = 1e-4;  // tanh only
  FrictionLaw law = FrictionLaw::tanh;
};

struct ModelSpec {
  std::string name;
  // Adds the arm's bodies, mobilizers, constraints and gravity to the empty
  // subsystems. Called once, by build_model().
  std::function<void(S::SimbodyMatterSubsystem&, S::GeneralForceSubsystem&)> add_multibody;
  std::vector<std::string> coordinate_names;   // one per coordinate (= per generalized speed without a map)
  // The coordinates as functions of the mobilities (coordinate_map.h); null:
  // the mobilities are the coordinates. Controllers, recorders and initial
  // conditions use the coordinates.
  std::shared_ptr<const CoordinateMap> coordinates;
  // Position-constraint accuracy (m for Simbody's unit weights) to which the
  // integrated mobilities are projected after every step (models with
  // constraints only; ArmSystem::project).
  double constraint_tolerance = 1e-10;
  std::vector<MuscleUnit> muscles;
  // Optional: every muscle's path in one call (muscle_path.h), used by
  // compute_muscle_paths() in place of the per-muscle paths; null = per muscle.
  // It must cover spec.muscles in order (build_model throws otherwise); with
  // no muscles left it is dropped.
  std::shared_ptr<const MusclePathSet> path_set;
  std::vector<JointFriction> friction;          // empty, or one per generalized speed
  // Every effective parameter of the arm (for the machine-readable record).
  std::map<std::string, double> parameters;
  // Let compute_accelerations() use the pin-tree fast path (pin_tree.h) when
  // the arm qualifies; false = always Simbody (for tests and benchmarks).
  bool allow_pin_tree_dynamics = true;
};

class Model {
 public:
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const std::string& name() const { return name_; }
  const S::MultibodySystem& system() const { return *system_; }
  const S::SimbodyMatterSubsystem& matter() const { return matter_; }
  const S::Force::DiscreteForces& applied_forces() const { return applied_; }
  const S::State& default_state() const { return default_state_; }

  int nq() const { return nq_; }
  int nu() const { return nu_; }
  int num_muscles() const { return static_cast<int>(muscles_.size()); }
  int num_muscle_states() const { return num_muscle_states_; }
  int muscle_state_offset(int i) const { return muscle_state_offsets_[static_cast<std::size_t>(i)]; }
  const MuscleModel& muscle(int i) const { return *muscles_[static_cast<std::size_t>(i)].muscle; }
  const MusclePath& path(int i) const { return *muscles_[static_cast<std::size_t>(i)].path; }
  // Every muscle's path in one call, or nullptr (ModelSpec::path_set).
  const MusclePathSet* path_set() const { return path_set_.get(); }
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  // Coordinates seen by controllers: nu without a map.
  int num_coordinates() const { return static_cast<int>(coordinate_names_.size()); }
  const CoordinateMap* coordinate_map() const { return coordinate_map_.get(); }
  // Counted once at build (Simbody's count costs a dynamic_cast; the
  // engine asks at every output sample).
  bool has_constraints() const { return has_constraints_; }
  double constraint_tolerance() const { return constraint_tolerance_; }
  const std::vector<JointFriction>& friction() const { return friction_; }
  // True if some joint has stick-slip friction with T > 0 (then the arm has
  // friction events, engine/stick_slip_friction.h).
  bool has_stick_slip_friction() const { return has_stick_slip_; }
  const std::map<std::string, double>& parameters() const { return parameters_; }
  // The arm as a plain pin tree, or nullptr if it does not qualify (or the
  // spec disallowed it); then Simbody computes the accelerations.
  const PinTree* pin_tree() const { return pin_tree_ ? &*pin_tree_ : nullptr; }
  // A constrained pin tree whose coordinate map has reduced kinematics: its
  // unconstrained tree for reduced_dynamics.h, or nullptr (then Simbody).
  const PinTree* reduced_tree() const { return reduced_tree_ ? &*reduced_tree_ : nullptr; }

 private:
  friend std::shared_ptr<const Model> build_model(ModelSpec spec);
  Model();

  std::string name_;
  std::unique_ptr<S::MultibodySystem> system_;
  S::SimbodyMatterSubsystem matter_;
  S::GeneralForceSubsystem forces_;
  S::Force::DiscreteForces applied_;
  S::State default_state_;
  int nq_ = 0, nu_ = 0, num_muscle_states_ = 0;
  std::vector<MuscleUnit> muscles_;
  std::shared_ptr<const MusclePathSet> path_set_;
  std::vector<int> muscle_state_offsets_;
  std::vector<std::string> coordinate_names_;
  std::shared_ptr<const CoordinateMap> coordinate_map_;
  double constraint_tolerance_ = 1e-10;
  std::vector<JointFriction> friction_;
  bool has_stick_slip_ = false;
  bool has_constraints_ = false;
  std::map<std::string, double> parameters_;
  std::optional<PinTree> pin_tree_;
  std::optional<PinTree> reduced_tree_;
};

// Throws std::invalid_argument if the spec is inconsistent.
std::shared_ptr<const Model> build_model(ModelSpec spec);

}  // namespace fesarm
