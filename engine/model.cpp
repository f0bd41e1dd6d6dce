#include "engine/model.h"

#include <stdexcept>

namespace fesarm {

// The subsystem handles are bound to system_ in the constructor body order:
// system_ first, then the handles (declaration order in model.h).
Model::Model()
    : system_(std::make_unique<S::MultibodySystem>()),
      matter_(*system_),
      forces_(*system_),
      applied_(forces_, matter_) {}

std::shared_ptr<const Model> build_model(ModelSpec spec) {
  if (!spec.add_multibody) throw std::invalid_argument("model '" + spec.name + "' has no multibody");
  std::shared_ptr<Model> m(new Model());
  m->name_ = spec.name;
  spec.add_multibody(m->matter_, m->forces_);
  m->default_state_ = m->system_->realizeTopology();
  m->system_->realizeModel(m->default_state_);
  m->nq_ = m->default_state_.getNQ();
  m->nu_ = m->default_state_.getNU();
  m->has_constraints_ = m->matter_.getNumConstraints() > 0;
  if (spec.allow_pin_tree_dynamics)
    m->pin_tree_ = extract_pin_tree(*m->system_, m->matter_, m->default_state_);
  if (spec.allow_pin_tree_dynamics && m->matter_.getNumConstraints() > 0 && spec.coordinates &&
      spec.coordinates->has_reduced_kinematics())
    m->reduced_tree_ = extract_pin_tree(*m->system_, m->matter_, m->default_state_, true);
  const int nc = spec.coordinates ? spec.coordinates->num_coordinates() : m->nu_;
  if (static_cast<int>(spec.coordinate_names.size()) != nc)
    throw std::invalid_argument("model '" + spec.name + "': coordinate names do not match the " +
                                (spec.coordinates ? "coordinate map" : "mobilities"));
  if (m->matter_.getNumConstraints() > 0 && !(spec.constraint_tolerance > 0.0 && spec.constraint_tolerance < 1e-3))
    throw std::invalid_argument("model '" + spec.name + "': constraint tolerance must be in (0, 1e-3)");
  if (!spec.friction.empty() && static_cast<int>(spec.friction.size()) != m->nu_)
    throw std::invalid_argument("model '" + spec.name + "': friction needs one entry per mobility");
  if (spec.friction.empty()) spec.friction.assign(static_cast<std::size_t>(m->nu_), JointFriction{});
  for (const JointFriction& f : spec.friction)
    if (!(f.torque_Nm >= 0.0) || !(f.smoothing_speed_radps > 0.0))
      throw std::invalid_argument("model '" + spec.name + "': friction torque must be >= 0 and smoothing > 0");
  for (const JointFriction& f : spec.friction)
    if (f.law == FrictionLaw::stick_slip && f.torque_Nm > 0.0) m->has_stick_slip_ = true;
  if (m->has_stick_slip_ && m->nq_ != m->nu_)
    throw std::invalid_argument("model '" + spec.name + "': stick-slip friction needs qdot = u (one q per u)");
  int offset = 0;
  for (const MuscleUnit& mu : spec.muscles) {
    if (!mu.muscle || !mu.path) throw std::invalid_argument("model '" + spec.name + "': muscle without model or path");
    m->muscle_state_offsets_.push_back(offset);
    offset += mu.muscle->num_states();
  }
  m->num_muscle_states_ = offset;
  if (spec.muscles.empty()) spec.path_set = nullptr;  // no muscles: no paths to compute
  if (spec.path_set && spec.path_set->num_muscles() != static_cast<int>(spec.muscles.size()))
    throw std::invalid_argument("model '" + spec.name + "': the path set has " +
                                std::to_string(spec.path_set->num_muscles()) + " muscles, the model " +
                                std::to_string(spec.muscles.size()));
  m->path_set_ = std::move(spec.path_set);
  m->muscles_ = std::move(spec.muscles);
  m->coordinate_names_ = std::move(spec.coordinate_names);
  m->coordinate_map_ = std::move(spec.coordinates);
  m->constraint_tolerance_ = spec.constraint_tolerance;
  m->friction_ = std::move(spec.friction);
  m->parameters_ = std::move(spec.parameters);
  return m;
}

}  // namespace fesarm
