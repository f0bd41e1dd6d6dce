#pragma once
// Published values of Jagodnik & van den Bogert 2010, Tables 3 and 4, for
// side-by-side comparison (never fed back as results).
#include <string>

namespace fesarm::jagodnik2010_paper {

struct Table3Row {
  const char* controller;
  double cost, error_deg, effort_N;
};
inline constexpr Table3Row kTable3[] = {
    {"24", 13.69, 11.54, 42.99}, {"16", 13.94, 11.57, 47.38}, {"2", 14.51, 11.93, 51.66}};

struct Table4Row {
  const char* controller;
  const char* test;
  double error_deg, ss_error_deg, effort_N;
  int failed;
};
inline constexpr Table4Row kTable4[] = {
    {"24", "generality", 5.29, 1.03, 22.18, 0},   {"24", "robustness", 7.28, 3.95, 15.69, 107},
    {"24", "friction", 5.62, 2.97, 22.29, 2},     {"24", "doubled_mass", 5.98, 1.23, 30.91, 0},
    {"16", "generality", 5.32, 1.09, 23.26, 0},   {"16", "robustness", 7.41, 4.41, 15.99, 117},
    {"16", "friction", 5.70, 3.00, 23.61, 6},     {"16", "doubled_mass", 6.02, 1.40, 31.88, 0},
    {"2", "generality", 5.50, 1.17, 25.10, 0},    {"2", "robustness", 7.51, 4.59, 17.31, 122},
    {"2", "friction", 6.08, 4.06, 26.83, 14},     {"2", "doubled_mass", 6.18, 1.55, 34.50, 0},
};

// §3.1: "The largest differences between corresponding gains for different
// optimizations of the same controller were 9.27%, 12.01% and 0.12% for 24-,
// 16- and 2-parameter controllers" (two SA seeds each).
struct SeedGainDifference {
  const char* controller;
  double largest_percent;
};
inline constexpr SeedGainDifference kSeedGainDifference[] = {{"24", 9.27}, {"16", 12.01}, {"2", 0.12}};

inline const Table3Row* table3(const std::string& c) {
  for (const auto& r : kTable3)
    if (c == r.controller) return &r;
  return nullptr;
}
inline const Table4Row* table4(const std::string& c, const std::string& t) {
  for (const auto& r : kTable4)
    if (c == r.controller && t == r.test) return &r;
  return nullptr;
}
inline const SeedGainDifference* seed_gain_difference(const std::string& c) {
  for (const auto& r : kSeedGainDifference)
    if (c == r.controller) return &r;
  return nullptr;
}

}  // namespace fesarm::jagodnik2010_paper
