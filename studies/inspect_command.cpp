#include "studies/inspect_command.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "arm_models/holzbaur2005/arm_statics.h"
#include "arm_models/holzbaur2005/muscle_geometry.h"
#include "engine/config_reader.h"

namespace fesarm {

namespace {

struct Posture {
  std::string name;
  Eigen::VectorXd q;  // rad
};

Eigen::VectorXd parse_q(const std::string& s, bool degrees) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0' || !std::isfinite(x))
      throw ConfigError("--q '" + s + "': bad number '" + cell + "'");
    v.push_back(x);
  }
  if (v.size() != 5) throw ConfigError("--q '" + s + "': expected 5 comma-separated angles");
  Eigen::VectorXd q(5);
  for (int i = 0; i < 5; ++i) q[i] = degrees ? v[i] * M_PI / 180.0 : v[i];
  return q;
}

}  // namespace

int run_inspect(const std::string& config_path, const std::vector<std::string>& q_args, bool degrees,
                const std::string& format, const std::vector<std::string>& overrides) {
  HolzbaurArmOptions o;
  o.osim_path = holzbaur2005_default_osim_path();
  std::vector<Posture> postures;
  if (!config_path.empty()) {
    const Config c = Config::from_file(config_path, overrides);
    o.body_mass_kg = c.number("arm.body_mass_kg", o.body_mass_kg, 1.0, 500.0);
    o.body_height_m = c.number("arm.body_height_m", o.body_height_m, 0.5, 2.5);
    o.lengths_from_height = c.boolean("arm.lengths_from_height", o.lengths_from_height);
    o.fes_force_scale = c.number("arm.fes_force_scale", o.fes_force_scale, 0.0, 2.0, true);
    const std::string muscles = c.string("arm.muscles", std::string("fes16"), {"fes16", "all"});
    if (muscles == "all") o.muscles.clear();
    const bool deg = c.boolean("postures_in_degrees", true);
    for (const std::string& k : c.keys_of("postures")) {
      const auto v = c.numbers("postures." + k, std::nullopt, 5, -1e3, 1e3);
      Posture p{k, Eigen::VectorXd(5)};
      for (int i = 0; i < 5; ++i) p.q[i] = deg ? v[i] * M_PI / 180.0 : v[i];
      postures.push_back(p);
    }
    c.reject_unknown();
  }
  int n = 0;
  for (const std::string& s : q_args) postures.push_back({"q" + std::to_string(n++), parse_q(s, degrees)});
  if (postures.empty()) postures.push_back({"zero", Eigen::VectorXd::Zero(5)});
  if (format != "csv" && format != "json") throw ConfigError("--format must be csv or json");

  const auto arm = HolzbaurArm::load(o);
  auto data = make_holzbaur_data(*arm);
  const auto& qn = arm->coordinate_names();
  const bool csv = format == "csv";
  if (csv) std::printf("posture,quantity,item,elv_angle,shoulder_elv,shoulder_rot,elbow_flexion,pro_sup\n");
  else std::printf("{\"model\": \"holzbaur2005\", \"units\": \"m, rad, N m\", \"postures\": [\n");
  for (std::size_t pi = 0; pi < postures.size(); ++pi) {
    const Posture& p = postures[pi];
    compute_muscle_geometry(*arm, data, p.q);
    const auto g = gravity_torque_Nm(*arm, data, p.q);
    const Eigen::Vector3d e = endpoint_position_m(*arm, data, p.q);
    const auto J = endpoint_jacobian(*arm, data, p.q);
    const Eigen::Vector3d nrm = palm_normal(*arm, data, p.q);
    auto row = [&](const char* quantity, const std::string& item, const double* v, int count) {
      std::printf("%s,%s,%s", p.name.c_str(), quantity, item.c_str());
      for (int i = 0; i < 5; ++i) {
        if (i < count) std::printf(",%.10g", v[i]);
        else std::printf(",");
      }
      std::printf("\n");
    };
    if (csv) {
      row("q_rad", "", p.q.data(), 5);
      for (int i = 0; i < arm->num_muscles(); ++i) {
        const double L = data.length_m[i];
        row("length_m", arm->muscle(i).name, &L, 1);
        double r[5];
        for (int j = 0; j < 5; ++j) r[j] = data.moment_arm_m(i, j);
        row("moment_arm_m", arm->muscle(i).name, r, 5);
      }
      row("gravity_torque_Nm", "", g.data(), 5);
      row("endpoint_m", "xyz", e.data(), 3);
      row("palm_normal", "xyz", nrm.data(), 3);
      for (int i = 0; i < 3; ++i) {
        double r[5];
        for (int j = 0; j < 5; ++j) r[j] = J(i, j);
        row("jacobian_m", std::string(1, "xyz"[i]), r, 5);
      }
    } else {
      auto arr = [](const double* v, int count) {
        std::string s = "[";
        char buf[32];
        for (int i = 0; i < count; ++i) { std::snprintf(buf, sizeof buf, "%.10g", v[i]); s += (i ? ", " : "") + std::string(buf); }
        return s + "]";
      };
      std::printf("  {\"name\": \"%s\", \"q_rad\": %s,\n   \"coordinates\": [", p.name.c_str(), arr(p.q.data(), 5).c_str());
      for (int j = 0; j < 5; ++j) std::printf("%s\"%s\"", j ? ", " : "", qn[j].c_str());
      std::printf("],\n   \"muscles\": {\n");
      for (int i = 0; i < arm->num_muscles(); ++i) {
        double r[5];
        for (int j = 0; j < 5; ++j) r[j] = data.moment_arm_m(i, j);
        std::printf("    \"%s\": {\"length_m\": %.10g, \"moment_arm_m\": %s}%s\n", arm->muscle(i).name.c_str(),
                    data.length_m[i], arr(r, 5).c_str(), i + 1 < arm->num_muscles() ? "," : "");
      }
      std::printf("   },\n   \"gravity_torque_Nm\": %s,\n   \"endpoint_m\": %s,\n   \"palm_normal\": %s,\n   \"jacobian_m\": [",
                  arr(g.data(), 5).c_str(), arr(e.data(), 3).c_str(), arr(nrm.data(), 3).c_str());
      for (int i = 0; i < 3; ++i) {
        double r[5];
        for (int j = 0; j < 5; ++j) r[j] = J(i, j);
        std::printf("%s%s", i ? ", " : "", arr(r, 5).c_str());
      }
      std::printf("]}%s\n", pi + 1 < postures.size() ? "," : "");
    }
  }
  if (!csv) std::printf("]}\n");
  return 0;
}

}  // namespace fesarm
