#include "studies/jagodnik2010/controller_structure.h"

#include <stdexcept>

#include "arm_models/jagodnik2010_arm.h"

namespace fesarm {

namespace {
const char* kSensor[4] = {"phi1", "phi2", "phi1dot", "phi2dot"};

// Does muscle m cross joint j (Table 2 moment arm non-zero)?
double moment_arm(int m, int j) {
  const auto& row = jagodnik2010_muscles()[static_cast<std::size_t>(m)];
  return j == 0 ? row.d1_m : row.d2_m;
}
bool free_entry(GainStructure s, int m, int col) {
  if (s == GainStructure::full24) return true;
  return moment_arm(m, col % 2) != 0.0;
}
double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace

GainStructure gain_structure_from_string(const std::string& n) {
  if (n == "24") return GainStructure::full24;
  if (n == "16") return GainStructure::mono16;
  if (n == "2") return GainStructure::shared2;
  if (n == "p1") return GainStructure::p_only1;
  if (n == "pid") return GainStructure::pid3;
  throw std::invalid_argument("unknown controller structure '" + n + "' (known: 24, 16, 2, p1, pid)");
}

std::string to_string(GainStructure s) {
  switch (s) {
    case GainStructure::full24: return "24";
    case GainStructure::mono16: return "16";
    case GainStructure::shared2: return "2";
    case GainStructure::p_only1: return "p1";
    case GainStructure::pid3: return "pid";
  }
  return "?";
}

int parameter_count(GainStructure s) {
  switch (s) {
    case GainStructure::full24: return 24;
    case GainStructure::mono16: return 16;
    case GainStructure::shared2: return 2;
    case GainStructure::p_only1: return 1;
    case GainStructure::pid3: return 3;
  }
  return 0;
}

Eigen::MatrixXd gain_matrix(GainStructure s, const Eigen::VectorXd& p) {
  if (p.size() != parameter_count(s))
    throw std::invalid_argument("controller structure " + to_string(s) + " needs " +
                                std::to_string(parameter_count(s)) + " parameters, got " +
                                std::to_string(p.size()));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, s == GainStructure::pid3 ? 6 : 4);
  if (s == GainStructure::shared2 || s == GainStructure::p_only1 || s == GainStructure::pid3) {
    const double kp = p[0], kd = s == GainStructure::p_only1 ? 0.0 : p[1];
    for (int m = 0; m < 6; ++m)
      for (int j = 0; j < 2; ++j) {
        G(m, j) = -sign(moment_arm(m, j)) * kp;
        G(m, 2 + j) = -sign(moment_arm(m, j)) * kd;
        if (s == GainStructure::pid3) G(m, 4 + j) = -sign(moment_arm(m, j)) * p[2];
      }
    return G;
  }
  int k = 0;
  for (int m = 0; m < 6; ++m)
    for (int c = 0; c < 4; ++c)
      if (free_entry(s, m, c)) G(m, c) = p[k++];
  return G;
}

Eigen::VectorXd parameters_from_gains(GainStructure s, const Eigen::MatrixXd& G) {
  Eigen::VectorXd p(parameter_count(s));
  if (s == GainStructure::shared2 || s == GainStructure::p_only1 || s == GainStructure::pid3) {
    double kp = 0, kd = 0, ki = 0;
    int n = 0;
    for (int m = 0; m < 6; ++m)
      for (int j = 0; j < 2; ++j)
        if (moment_arm(m, j) != 0.0) {
          kp += -sign(moment_arm(m, j)) * G(m, j);
          kd += -sign(moment_arm(m, j)) * G(m, 2 + j);
          if (G.cols() == 6) ki += -sign(moment_arm(m, j)) * G(m, 4 + j);
          ++n;
        }
    p[0] = kp / n;
    if (s != GainStructure::p_only1) p[1] = kd / n;
    if (s == GainStructure::pid3) p[2] = ki / n;
    return p;
  }
  int k = 0;
  for (int m = 0; m < 6; ++m)
    for (int c = 0; c < 4; ++c)
      if (free_entry(s, m, c)) p[k++] = G(m, c);
  return p;
}

std::vector<std::string> parameter_names(GainStructure s) {
  if (s == GainStructure::shared2) return {"Kp", "Kd"};
  if (s == GainStructure::p_only1) return {"Kp"};
  if (s == GainStructure::pid3) return {"Kp", "Kd", "Ki"};
  std::vector<std::string> names;
  for (int m = 0; m < 6; ++m)
    for (int c = 0; c < 4; ++c)
      if (free_entry(s, m, c))
        names.push_back(std::string("G[") + jagodnik2010_muscles()[static_cast<std::size_t>(m)].name +
                        "][" + kSensor[c] + "]");
  return names;
}

}  // namespace fesarm
