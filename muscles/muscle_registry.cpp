#include "muscles/muscle_registry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fesarm {

void MuscleRegistry::add(MuscleTypeInfo info) {
  if (info.name.empty() || !info.make)
    throw std::invalid_argument("muscle type needs a name and a factory");
  const std::string name = info.name;
  if (!types_.emplace(name, std::move(info)).second)
    throw std::invalid_argument("muscle type '" + name + "' is already registered");
}

bool MuscleRegistry::contains(const std::string& name) const {
  return types_.count(name) != 0;
}

std::vector<std::string> MuscleRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : types_) out.push_back(kv.first);
  return out;
}

const MuscleTypeInfo& MuscleRegistry::get(const std::string& name) const {
  auto it = types_.find(name);
  if (it == types_.end()) {
    std::ostringstream msg;
    msg << "unknown muscle model '" << name << "' (known:";
    for (const auto& kv : types_) msg << ' ' << kv.first;
    msg << ')';
    throw std::invalid_argument(msg.str());
  }
  return it->second;
}

NamedValues MuscleRegistry::resolve_constants(const std::string& type,
                                              const NamedValues& overrides) const {
  const MuscleTypeInfo& info = get(type);
  NamedValues values;
  for (const ConstantSpec& c : info.constants) values[c.key] = c.default_value;
  for (const auto& [key, value] : overrides) {
    const ConstantSpec* spec = nullptr;
    for (const ConstantSpec& c : info.constants)
      if (c.key == key) spec = &c;
    if (!spec) {
      std::ostringstream msg;
      msg << "unknown constant '" << key << "' for muscle model '" << type << "' (known:";
      for (const ConstantSpec& c : info.constants) msg << ' ' << c.key;
      msg << ')';
      throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(value) || value < spec->min_value || value > spec->max_value) {
      std::ostringstream msg;
      msg << "muscle constant '" << key << "' = " << value << " is outside ["
          << spec->min_value << ", " << spec->max_value << "] " << spec->unit;
      throw std::invalid_argument(msg.str());
    }
    values[key] = value;
  }
  return values;
}

std::unique_ptr<MuscleModel> MuscleRegistry::make(const std::string& type,
                                                  const MuscleParameters& params,
                                                  const NamedValues& overrides) const {
  if (!(params.max_isometric_force_N > 0.0) || !std::isfinite(params.max_isometric_force_N) ||
      !(params.optimal_fibre_length_m > 0.0) || !std::isfinite(params.optimal_fibre_length_m) ||
      !(params.tendon_slack_length_m > 0.0) || !std::isfinite(params.tendon_slack_length_m)) {
    std::ostringstream msg;
    msg << "muscle '" << params.name << "': Fmax (" << params.max_isometric_force_N
        << " N), Lceopt (" << params.optimal_fibre_length_m << " m) and Lslack ("
        << params.tendon_slack_length_m << " m) must be positive and finite";
    throw std::invalid_argument(msg.str());
  }
  return get(type).make(params, resolve_constants(type, overrides));
}

}  // namespace fesarm
