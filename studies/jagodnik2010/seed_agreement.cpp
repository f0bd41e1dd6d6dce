#include "studies/jagodnik2010/seed_agreement.h"

#include <cstdio>
#include <map>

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
  return seed_agreement_table(rows, "paper_largest_gain_difference_percent", paper_percent);
}

}  // namespace fesarm
