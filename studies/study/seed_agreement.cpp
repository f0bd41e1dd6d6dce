#include "studies/study/seed_agreement.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

namespace fesarm {

namespace {
std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
}  // namespace

std::vector<SeedAgreement> seed_agreement(const std::vector<SeedRun>& runs) {
  std::map<std::string, const SeedRun*> best;  // lowest cost per controller; the first wins a tie
  for (const SeedRun& r : runs) {
    const SeedRun*& b = best[r.controller];
    if (!b || r.cost < b->cost) b = &r;
  }
  std::vector<SeedAgreement> rows;
  for (const SeedRun& r : runs) {
    const SeedRun& b = *best.at(r.controller);
    if (r.gains.rows() != b.gains.rows() || r.gains.cols() != b.gains.cols())
      throw std::invalid_argument("seed agreement: controller " + r.controller +
                                  " has gain matrices of different sizes");
    SeedAgreement a;
    a.controller = r.controller;
    a.seed = r.seed;
    a.is_best = &r == &b;
    a.cost = r.cost;
    a.cost_above_best_relative = (r.cost - b.cost) / b.cost;
    const Eigen::MatrixXd d = r.gains - b.gains;
    a.max_gain_difference = d.size() ? d.cwiseAbs().maxCoeff() : 0.0;
    const double norm = b.gains.norm();
    a.gain_difference_relative = norm > 0.0 ? d.norm() / norm : d.norm();
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      const double g_best = b.gains(i), g = r.gains(i);
      if (g_best == 0.0 && g == 0.0) continue;  // a structural zero
      const double percent =
          g_best == 0.0 ? std::numeric_limits<double>::infinity() : 100.0 * std::fabs(d(i)) / std::fabs(g_best);
      a.largest_gain_difference_percent = std::fmax(a.largest_gain_difference_percent, percent);
    }
    rows.push_back(a);
  }
  return rows;
}

std::string seed_agreement_table(const std::vector<SeedAgreement>& rows, const std::string& reference_column,
                                 const std::function<std::string(const std::string&)>& reference) {
  std::string csv =
      "controller,seed,best,cost,cost_above_best_relative,max_gain_difference,gain_difference_relative,"
      "largest_gain_difference_percent" + (reference ? "," + reference_column : std::string()) + "\n";
  for (const auto& r : rows)
    csv += r.controller + "," + std::to_string(r.seed) + "," + (r.is_best ? "true" : "false") + "," +
           fmt("%.6f", r.cost) + "," + fmt("%.6e", r.cost_above_best_relative) + "," +
           fmt("%.6e", r.max_gain_difference) + "," + fmt("%.6e", r.gain_difference_relative) + "," +
           fmt("%.6f", r.largest_gain_difference_percent) + (reference ? "," + reference(r.controller) : std::string()) +
           "\n";
  return csv;
}

}  // namespace fesarm
