#include "studies/optimiser_config.h"

namespace fesarm {

SimulatedAnnealingSettings read_sa_settings(const Config& c) {
  SimulatedAnnealingSettings sa;
  sa.initial_temperature = c.number("sa.initial_temperature", 5.0, 0.0, 1e6, true);
  sa.rt = c.number("sa.rt", 0.9, 0.0, 1.0, true);
  sa.ns = static_cast<int>(c.integer("sa.ns", 20, 1, 100000));
  sa.nt = static_cast<int>(c.integer("sa.nt", 5, 1, 100000));
  sa.min_temperature = c.number("sa.min_temperature", 1e-6, 0.0, 1e6, true);
  sa.max_evaluations = c.integer("sa.max_evaluations", 0, 0, 1000000000);
  sa.checkpoint.every_s = c.number("sa.checkpoint_every_s", 60.0, 0.0, 1e6);
  // docs/optimisation.md "Random streams": counter (Philox, the default since
  // issue 27, same result for any speculation depth) or fesarm 0.1.0's mt19937_64.
  sa.random_stream = sa_random_stream_from_string(c.string("sa.random_stream", "counter", {"counter", "mt19937_64"}));
  // Which trial points a speculative round evaluates (sa.speculation of them):
  // "tree" (the default) or "linear"; the result is the same for both.
  sa.speculation_mode = sa_speculation_mode_from_string(c.string("sa.speculation_mode", "tree", {"tree", "linear"}));
  return sa;
}

CmaesSettings read_cmaes_settings(const Config& c) {
  CmaesSettings s;
  s.max_evaluations = c.integer("cmaes.max_evaluations", 600, 1, 1000000000);
  s.initial_sigma = c.number("cmaes.initial_sigma", 0.1, 0.0, 1.0, true);
  s.population_size = static_cast<int>(c.integer("cmaes.population_size", 0, 0, 10000));
  // Cost differences below ~1e-4 are below the integrator's accuracy (rtol 1e-6).
  s.tolfun = c.number("cmaes.tolfun", 1e-4, 0.0, 1e3);
  s.tolx = c.number("cmaes.tolx", 1e-6, 0.0, 1e3);
  return s;
}

namespace {
template <class Settings>
void check(const Config& c, const Settings& settings, int n, const std::map<std::string, std::string>& keys) {
  try {
    validate(settings, n);
  } catch (const InvalidSetting& e) {
    const auto k = keys.find(e.setting);
    c.fail(k != keys.end() ? k->second : e.setting, e.what());
  }
}
}  // namespace

void require_valid(const Config& c, const SimulatedAnnealingSettings& s, int n) {
  check(c, s, n,
        {{"ns", "sa.ns"}, {"nt", "sa.nt"}, {"rt", "sa.rt"}, {"initial_temperature", "sa.initial_temperature"},
         {"min_temperature", "sa.min_temperature"}, {"max_evaluations", "sa.max_evaluations"},
         {"checkpoint.every_s", "sa.checkpoint_every_s"}, {"speculation", "sa.speculation"}});
}

void require_valid(const Config& c, const CmaesSettings& s, int n, const std::map<std::string, std::string>& renamed) {
  std::map<std::string, std::string> keys{
      {"population_size", "cmaes.population_size"}, {"initial_sigma", "cmaes.initial_sigma"},
      {"max_evaluations", "cmaes.max_evaluations"}, {"tolfun", "cmaes.tolfun"}, {"tolx", "cmaes.tolx"}};
  for (const auto& [k, v] : renamed) keys[k] = v;
  check(c, s, n, keys);
}

}  // namespace fesarm
