#include "studies/study/gain_layout.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "studies/jagodnik2010/controller_structure.h"

namespace fesarm {

Eigen::MatrixXd gains(const GainLayout& l, const Eigen::VectorXd& p) {
  if (p.size() != l.dimension())
    throw std::invalid_argument("gain layout needs " + std::to_string(l.dimension()) + " parameters, got " +
                                std::to_string(p.size()));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(l.rows, l.cols);
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) {
      const GainEntry& e = l.at(r, c);
      G(r, c) = e.parameter >= 0 ? e.coefficient * p[e.parameter] : e.coefficient;
    }
  return G;
}

Eigen::VectorXd parameters_from_gains(const GainLayout& l, const Eigen::MatrixXd& G) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(l.dimension());
  Eigen::VectorXi n = Eigen::VectorXi::Zero(l.dimension());
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) {
      const GainEntry& e = l.at(r, c);
      if (e.parameter < 0 || e.coefficient == 0.0) continue;
      const double g = r < G.rows() && c < G.cols() ? G(r, c) : 0.0;
      const double term = e.coefficient == 1.0 ? g : (e.coefficient == -1.0 ? -g : g / e.coefficient);
      // The first term as it is (a single entry keeps a gain of -0 as -0).
      sum[e.parameter] = n[e.parameter] == 0 ? term : sum[e.parameter] + term;
      ++n[e.parameter];
    }
  for (int k = 0; k < l.dimension(); ++k)
    if (n[k] > 1) sum[k] /= n[k];
  return sum;
}

// The structures' matrices bit for bit, signed zeros included: an entry the
// structure writes as -sign(d) p with d = 0 is the parameter times -0
// (its sign follows p's), and a fixed entry keeps the structure's zero.
GainLayout jagodnik_layout(const std::string& name) {
  const GainStructure s = gain_structure_from_string(name);
  GainLayout l;
  l.parameters = parameter_names(s);
  const int n = parameter_count(s);
  const Eigen::MatrixXd G0 = gain_matrix(s, Eigen::VectorXd::Zero(n));
  l.rows = static_cast<int>(G0.rows());
  l.cols = static_cast<int>(G0.cols());
  l.entries.assign(static_cast<std::size_t>(l.rows * l.cols), GainEntry{});
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) l.entries[static_cast<std::size_t>(r * l.cols + c)].coefficient = G0(r, c);
  std::vector<bool> zero_coefficient(l.entries.size(), false);
  for (int k = 0; k < n; ++k) {
    const Eigen::MatrixXd Gk = gain_matrix(s, Eigen::VectorXd::Unit(n, k));
    Eigen::VectorXd minus = Eigen::VectorXd::Zero(n);  // not -Unit: its other entries would be -0
    minus[k] = -1.0;
    const Eigen::MatrixXd Gm = gain_matrix(s, minus);
    for (int r = 0; r < l.rows; ++r)
      for (int c = 0; c < l.cols; ++c) {
        const auto i = static_cast<std::size_t>(r * l.cols + c);
        GainEntry& e = l.entries[i];
        if (Gk(r, c) != 0.0) {
          if (e.parameter >= 0 && !zero_coefficient[i])
            throw std::logic_error("jagodnik_layout: an entry depends on two parameters");
          e = {k, Gk(r, c)};
          zero_coefficient[i] = false;
        } else if (std::signbit(Gk(r, c)) != std::signbit(Gm(r, c)) && e.parameter < 0) {
          e = {k, Gk(r, c)};  // +-0 times p_k
          zero_coefficient[i] = true;
        }
      }
  }
  return l;
}

GainLayout moment_arm_layout(const Eigen::MatrixXd& R, bool per_joint, bool pid,
                             const std::vector<std::string>& coordinate_names) {
  const int m = static_cast<int>(R.rows()), nq = static_cast<int>(R.cols());
  GainLayout l;
  l.rows = m;
  l.cols = (pid ? 3 : 2) * nq;
  l.entries.assign(static_cast<std::size_t>(l.rows * l.cols), GainEntry{});
  const int blocks = pid ? 3 : 2;
  const char* prefix[3] = {"Kp", "Kd", "Ki"};
  for (int b = 0; b < blocks; ++b) {
    if (per_joint)
      for (int j = 0; j < nq; ++j)
        l.parameters.push_back(std::string(prefix[b]) + "_" +
                               (j < static_cast<int>(coordinate_names.size()) ? coordinate_names[static_cast<std::size_t>(j)]
                                                                             : std::to_string(j)));
    else
      l.parameters.push_back(prefix[b]);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < nq; ++j)
        if (R(i, j) != 0.0)
          l.entries[static_cast<std::size_t>(i * l.cols + b * nq + j)] = {per_joint ? b * nq + j : b, -R(i, j)};
  }
  return l;
}

GainLayout parse_layout(const std::vector<std::string>& rows, const std::vector<std::string>& names) {
  GainLayout l;
  l.parameters = names;
  l.rows = static_cast<int>(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::istringstream in(rows[r]);
    std::vector<GainEntry> row;
    std::string tok;
    while (in >> tok) {
      const std::string where = "row " + std::to_string(r) + " entry " + std::to_string(row.size()) + " '" + tok + "'";
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end && *end == '\0' && end != tok.c_str()) {
        row.push_back({-1, v});
        continue;
      }
      double coef = 1.0;
      std::string name = tok;
      if (const auto star = tok.find('*'); star != std::string::npos) {
        const std::string c = tok.substr(0, star);
        coef = std::strtod(c.c_str(), &end);
        if (c.empty() || *end != '\0') throw std::invalid_argument(where + ": coefficient '" + c + "' is not a number");
        name = tok.substr(star + 1);
      } else if (!tok.empty() && (tok[0] == '-' || tok[0] == '+')) {
        coef = tok[0] == '-' ? -1.0 : 1.0;
        name = tok.substr(1);
      }
      int k = -1;
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) k = static_cast<int>(i);
      if (k < 0) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
        throw std::invalid_argument(where + ": '" + name + "' is neither a number nor a parameter (parameters: " +
                                    known + ")");
      }
      row.push_back({k, coef});
    }
    if (r == 0) l.cols = static_cast<int>(row.size());
    if (static_cast<int>(row.size()) != l.cols || row.empty())
      throw std::invalid_argument("row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                                  " entries, row 0 has " + std::to_string(l.cols));
    l.entries.insert(l.entries.end(), row.begin(), row.end());
  }
  std::vector<bool> used(names.size(), false);
  for (const GainEntry& e : l.entries)
    if (e.parameter >= 0) used[static_cast<std::size_t>(e.parameter)] = true;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!used[i]) throw std::invalid_argument("parameter '" + names[i] + "' appears in no entry");
  return l;
}

}  // namespace fesarm
