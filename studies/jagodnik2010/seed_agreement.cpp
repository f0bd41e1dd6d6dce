#include "studies/jagodnik2010/seed_agreement.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "studies/jagodnik2010/paper_values.h"

namespace fesarm {

namespace {
std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
std::string paper_percent(const std::string& controller) {
  const auto* p = jagodnik2010_paper::seed_gain_difference(controller);
  return p ? fmt("%.2f", p->largest_percent) : "";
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

std::string seed_agreement_markdown(const std::vector<SeedAgreement>& rows) {
  std::map<std::string, int> count;
  for (const auto& r : rows) ++count[r.controller];
  std::string table =
      "| controller | seed | cost | above the best | max \\|ΔG\\| | ‖ΔG‖/‖G‖ | largest gain difference % (fesarm) | "
      "(paper §3.1) |\n|---|---|---|---|---|---|---|---|\n";
  std::string sentences;
  for (const auto& r : rows) {
    if (count[r.controller] < 2) continue;
    const std::string dash = "—";
    table += "| " + r.controller + " | " + std::to_string(r.seed) + (r.is_best ? " (best)" : "") + " | " +
             fmt("%.6f", r.cost) + " | " + (r.is_best ? dash : fmt("%.1e", r.cost_above_best_relative)) + " | " +
             (r.is_best ? dash : fmt("%.4f", r.max_gain_difference)) + " | " +
             (r.is_best ? dash : fmt("%.2f %%", 100.0 * r.gain_difference_relative)) + " | " +
             (r.is_best ? dash : fmt("%.2f", r.largest_gain_difference_percent)) + " | " +
             (r.is_best ? dash : paper_percent(r.controller)) + " |\n";
    if (!r.is_best)
      sentences += "- Controller " + r.controller + ", seed " + std::to_string(r.seed) + ": cost " +
                   fmt("%.1e", r.cost_above_best_relative) + " relative above the best seed; the largest difference "
                   "between corresponding gains is " + fmt("%.2f %%", r.largest_gain_difference_percent) +
                   " (paper " + paper_percent(r.controller) + " %), the matrices differ by " +
                   fmt("%.2f %%", 100.0 * r.gain_difference_relative) + " of the norm.\n";
  }
  if (sentences.empty()) return "";
  return table + "\n" + sentences;
}

std::string seed_agreement_csv(const std::vector<SeedAgreement>& rows) {
  std::string csv =
      "controller,seed,best,cost,cost_above_best_relative,max_gain_difference,gain_difference_relative,"
      "largest_gain_difference_percent,paper_largest_gain_difference_percent\n";
  for (const auto& r : rows)
    csv += r.controller + "," + std::to_string(r.seed) + "," + (r.is_best ? "true" : "false") + "," +
           fmt("%.6f", r.cost) + "," + fmt("%.6e", r.cost_above_best_relative) + "," +
           fmt("%.6e", r.max_gain_difference) + "," + fmt("%.6e", r.gain_difference_relative) + "," +
           fmt("%.6f", r.largest_gain_difference_percent) + "," + paper_percent(r.controller) + "\n";
  return csv;
}

}  // namespace fesarm
