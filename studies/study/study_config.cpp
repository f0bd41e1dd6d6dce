#include "studies/study/study_config.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "optimisation/random.h"
#include "studies/jagodnik2010/reach_config.h"
#include "studies/jagodnik2010/reaching_tasks.h"
#include "studies/optimiser_config.h"
#include "studies/study/cost_terms.h"
#include "studies/simulate_arms/toml_arrays.h"

namespace fesarm {

namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// The config getters, each value also written into the effective config.
class Reader {
 public:
  Reader(const Config& c, toml::table& eff) : c_(c), eff_(eff) {}
  const Config& config() const { return c_; }

  double number(const std::string& k, std::optional<double> d, double lo, double hi, bool lo_ex = false) {
    const double v = c_.number(k, d, lo, hi, lo_ex);
    put(k, v);
    return v;
  }
  long integer(const std::string& k, std::optional<long> d, long lo, long hi) {
    const long v = c_.integer(k, d, lo, hi);
    put(k, static_cast<int64_t>(v));
    return v;
  }
  bool boolean(const std::string& k, bool d) {
    const bool v = c_.boolean(k, d);
    put(k, v);
    return v;
  }
  std::string string(const std::string& k, std::optional<std::string> d, const std::vector<std::string>& allowed = {}) {
    const std::string v = c_.string(k, d, allowed);
    put(k, v);
    return v;
  }
  Eigen::VectorXd numbers(const std::string& k, std::optional<std::vector<double>> d, std::size_t n, double lo,
                          double hi) {
    const auto v = c_.numbers(k, d, n, lo, hi);
    Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    put(k, to_toml_array(out));
    return out;
  }
  std::vector<std::string> strings(const std::string& k, std::optional<std::vector<std::string>> d,
                                   const std::vector<std::string>& allowed = {}) {
    const auto v = c_.strings(k, d, allowed);
    toml::array a;
    for (const auto& s : v) a.push_back(s);
    put(k, a);
    return v;
  }
  // rows x cols, rows from the array's own length.
  Eigen::MatrixXd matrix(const std::string& k, std::size_t cols, double lo, double hi) {
    std::size_t rows = 0;
    if (const auto* n = c_.table().at_path(k).node(); n && n->is_array()) rows = n->as_array()->size();
    if (rows == 0) c_.fail(k, "needs a non-empty array of arrays of " + std::to_string(cols) + " numbers");
    const auto m = c_.matrix(k, rows, cols, lo, hi);
    Eigen::MatrixXd out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t j = 0; j < cols; ++j) out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) = m[r][j];
    put(k, to_toml_array(out));
    return out;
  }
  template <class V>
  void put(const std::string& key, V&& v) {
    toml::table* t = &eff_;
    std::size_t from = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', from)) {
      const std::string part = key.substr(from, dot - from);
      if (!t->contains(part)) t->insert(part, toml::table{});
      t = (*t)[part].as_table();
      from = dot + 1;
    }
    t->insert_or_assign(key.substr(from), std::forward<V>(v));
  }

 private:
  const Config& c_;
  toml::table& eff_;
};

StudyArm read_arm(Reader& r, const MuscleRegistry& registry) {
  const Config& c = r.config();
  StudyArm a;
  a.model = c.string("arm.model", std::string("jagodnik2010"), {"jagodnik2010", "holzbaur2005"});
  if (a.model == "jagodnik2010") {
    a.jagodnik = read_arm_options(c, registry);
    r.put("arm", arm_table(a.jagodnik));
    r.put("muscle", muscle_table(a.jagodnik, registry));
    a.dofs = 2;
    a.coordinate_names = {"phi1", "phi2"};
    for (const auto& m : jagodnik2010_muscles()) a.muscle_names.push_back(m.name);
  } else {
    read_holzbaur_arm(c, registry, a.holzbaur);
    r.put("arm", holzbaur_arm_table(a.holzbaur));
    r.put("muscle", muscle_choice_table(a.holzbaur.muscle, registry));
    a.holzbaur_arm = load_arm(c, a.holzbaur.arm);
    a.dofs = kHolzbaurDofs;
    a.coordinate_names = a.holzbaur_arm->coordinate_names();
    for (int i = 0; i < a.holzbaur_arm->num_muscles(); ++i) a.muscle_names.push_back(a.holzbaur_arm->muscle(i).name);
  }
  a.muscles = static_cast<int>(a.muscle_names.size());
  return a;
}

// A task's angles inside the arm's coordinate ranges (Holzbaur; the
// Jagodnik arm has none).
void require_in_range(const Config& c, const StudyArm& arm, const std::string& key, const Eigen::VectorXd& deg) {
  if (!arm.holzbaur_arm) return;
  for (int j = 0; j < arm.dofs; ++j) {
    const double lo = arm.holzbaur_arm->range_min()[static_cast<std::size_t>(j)] / kRadPerDeg;
    const double hi = arm.holzbaur_arm->range_max()[static_cast<std::size_t>(j)] / kRadPerDeg;
    if (deg[j] < lo - 1e-9 || deg[j] > hi + 1e-9) {
      std::ostringstream why;
      why << "element " << j << " (" << arm.coordinate_names[static_cast<std::size_t>(j)] << " = " << deg[j]
          << " deg) is outside the model's range [" << lo << ", " << hi << "] deg";
      c.fail(key, why.str());
    }
  }
}

// A task set under `p` ("training", "test_tasks", "tests.NAME.tasks").
std::vector<StudyTask> read_tasks(Reader& r, const std::string& p, const StudyArm& arm,
                                  const std::vector<StudyTask>* fallback) {
  const Config& c = r.config();
  if (fallback && !c.has(p)) return *fallback;
  const bool jag = arm.model == "jagodnik2010";
  const std::string kind = r.string(p + ".kind", jag ? std::optional<std::string>("jagodnik2010_training") : std::nullopt,
                                    {"jagodnik2010_training", "listed", "random"});
  std::vector<StudyTask> tasks;
  const std::size_t n = static_cast<std::size_t>(arm.dofs);
  if (kind == "jagodnik2010_training") {
    if (!jag) c.fail(p + ".kind", "the Jagodnik 2010 training tasks are for arm.model = \"jagodnik2010\"");
    for (const ReachingTask& t : training_tasks()) tasks.push_back({t.start_deg, t.target_deg});
  } else if (kind == "listed") {
    const Eigen::MatrixXd s = r.matrix(p + ".start_deg", n, -360, 360);
    const Eigen::MatrixXd t = r.matrix(p + ".target_deg", n, -360, 360);
    if (s.rows() != t.rows())
      c.fail(p + ".target_deg", "needs as many rows as " + p + ".start_deg (" + std::to_string(s.rows()) + ")");
    for (Eigen::Index i = 0; i < s.rows(); ++i) tasks.push_back({s.row(i).transpose(), t.row(i).transpose()});
  } else {
    const int count = static_cast<int>(r.integer(p + ".count", std::nullopt, 1, 100000));
    const auto seed = static_cast<std::uint64_t>(r.integer(p + ".seed", 1, 0, 1L << 62));
    auto dflt = [&](double v) {
      return jag ? std::optional<std::vector<double>>(std::vector<double>(n, v)) : std::nullopt;
    };
    const Eigen::VectorXd slo = r.numbers(p + ".start_min_deg", dflt(20.0), n, -360, 360);
    const Eigen::VectorXd shi = r.numbers(p + ".start_max_deg", dflt(80.0), n, -360, 360);
    const Eigen::VectorXd tlo = r.numbers(p + ".target_min_deg", dflt(20.0), n, -360, 360);
    const Eigen::VectorXd thi = r.numbers(p + ".target_max_deg", dflt(80.0), n, -360, 360);
    for (Eigen::Index j = 0; j < slo.size(); ++j) {
      if (!(slo[j] <= shi[j])) c.fail(p + ".start_max_deg", "must not be below start_min_deg, element " + std::to_string(j));
      if (!(tlo[j] <= thi[j])) c.fail(p + ".target_max_deg", "must not be below target_min_deg, element " + std::to_string(j));
    }
    require_in_range(c, arm, p + ".start_min_deg", slo);
    require_in_range(c, arm, p + ".start_max_deg", shi);
    require_in_range(c, arm, p + ".target_min_deg", tlo);
    require_in_range(c, arm, p + ".target_max_deg", thi);
    tasks = draw_tasks(count, seed, slo, shi, tlo, thi);
  }
  for (const StudyTask& t : tasks) {
    require_in_range(c, arm, p + ".start_deg", t.start_deg);
    require_in_range(c, arm, p + ".target_deg", t.target_deg);
  }
  return tasks;
}

StudyController read_controller(Reader& r, const std::string& name, const StudyConfig& s,
                                const MuscleRegistry& registry) {
  const Config& c = r.config();
  const std::string p = "controllers." + name;
  StudyController k;
  k.name = name;
  const bool jag = s.arm.model == "jagodnik2010";
  std::vector<std::string> layouts{"moment_arm", "moment_arm_per_joint", "explicit"};
  if (jag) layouts.insert(layouts.begin(), {"jagodnik2010_24", "jagodnik2010_16", "jagodnik2010_2", "jagodnik2010_p1", "jagodnik2010_pid"});
  k.layout_name = r.string(p + ".layout", std::nullopt, layouts);
  const int nq = s.arm.dofs;
  if (k.layout_name.rfind("jagodnik2010_", 0) == 0) {
    k.layout = jagodnik_layout(k.layout_name.substr(13));
  } else if (k.layout_name == "explicit") {
    const auto names = r.strings(p + ".parameters", std::nullopt);
    const auto rows = r.strings(p + ".gains", std::nullopt);
    try {
      k.layout = parse_layout(rows, names);
    } catch (const std::invalid_argument& e) {
      c.fail(p + ".gains", e.what());
    }
    if (k.layout.rows != s.arm.muscles || (k.layout.cols != 2 * nq && k.layout.cols != 3 * nq))
      c.fail(p + ".gains", "needs " + std::to_string(s.arm.muscles) + " rows (muscles) of " + std::to_string(2 * nq) +
                               " (PD: q, qdot) or " + std::to_string(3 * nq) + " (PID: q, qdot, integral) entries, has " +
                               std::to_string(k.layout.rows) + " x " + std::to_string(k.layout.cols));
  } else {
    const bool pid = r.string(p + ".type", std::string("pd"), {"pd", "pid"}) == "pid";
    const Eigen::VectorXd posture = r.numbers(p + ".posture_deg", std::vector<double>(
        s.training.front().target_deg.data(), s.training.front().target_deg.data() + nq), static_cast<std::size_t>(nq), -360, 360);
    require_in_range(c, s.arm, p + ".posture_deg", posture);
    std::shared_ptr<const Model> model;
    if (jag) {
      model = build_model(make_jagodnik2010_arm(s.arm.jagodnik, registry));
    } else {
      try {
        model = build_model(make_holzbaur2005_spec(s.arm.holzbaur_arm, registry, s.arm.holzbaur.muscle.model,
                                                   s.arm.holzbaur.muscle.constants));
      } catch (const std::invalid_argument& e) {
        c.fail("muscle.model", e.what());
      }
    }
    k.layout = moment_arm_layout(normalised_moment_arms(*model, posture * kRadPerDeg),
                                 k.layout_name == "moment_arm_per_joint", pid, s.arm.coordinate_names);
  }
  const int n = k.layout.dimension();
  const auto un = static_cast<std::size_t>(n);
  const double bound = r.number(p + ".bound", 2.0, 0.0, 1e3, true);
  k.lower = r.numbers(p + ".lower", std::vector<double>(un, -bound), un, -1e3, 1e3);
  k.upper = r.numbers(p + ".upper", std::vector<double>(un, bound), un, -1e3, 1e3);
  for (int i = 0; i < n; ++i)
    if (!(k.lower[i] < k.upper[i]))
      c.fail(p + ".upper", "element " + std::to_string(i) + " (" + k.layout.parameters[static_cast<std::size_t>(i)] +
                               ") must be above lower");
  const Eigen::VectorXd mid = 0.5 * (k.lower + k.upper);
  k.start = r.numbers(p + ".start", std::vector<double>(mid.data(), mid.data() + n), un, -1e3, 1e3);
  for (int i = 0; i < n; ++i)
    if (k.start[i] < k.lower[i] || k.start[i] > k.upper[i])
      c.fail(p + ".start", "element " + std::to_string(i) + " (" + k.layout.parameters[static_cast<std::size_t>(i)] +
                               ") is outside [lower, upper]");
  return k;
}

ArmPerturbation read_perturbation(Reader& r, const std::string& p, const StudyArm& arm) {
  const Config& c = r.config();
  ArmPerturbation a;
  const bool jag = arm.model == "jagodnik2010";
  a.mass_scale = r.number(p + ".mass_scale", 1.0, 0.0, 100.0, true);
  a.strength_scale = r.number(p + ".strength_scale", 1.0, 0.0, 10.0, true);
  if (c.has(p + ".friction_Nm") || c.has(p + ".friction_model")) {
    if (!jag) c.fail(c.has(p + ".friction_Nm") ? p + ".friction_Nm" : p + ".friction_model",
                     "joint friction is a perturbation of arm.model = \"jagodnik2010\" only");
    a.friction_Nm = r.number(p + ".friction_Nm", arm.jagodnik.friction_Nm, 0.0, 100.0);
    a.friction_model = r.string(p + ".friction_model", std::string(arm.jagodnik.friction_law == FrictionLaw::stick_slip ? "stick_slip" : "tanh"),
                                {"tanh", "stick_slip"});
  }
  if (c.has(p + ".strength_random")) {
    if (!jag) c.fail(p + ".strength_random", "per-muscle random strengths are a perturbation of arm.model = \"jagodnik2010\" only");
    const Eigen::VectorXd range = r.numbers(p + ".strength_random", std::nullopt, 2, 0.0, 10.0);
    if (!(range[0] <= range[1])) c.fail(p + ".strength_random", "needs [min, max] with min <= max");
    a.random_strength = true;
    a.strength_min = range[0];
    a.strength_max = range[1];
    a.strength_seed = static_cast<std::uint64_t>(r.integer(p + ".strength_seed", 4, 0, 1L << 62));
    a.strength_per_arm = r.string(p + ".strength_draw", std::string("per_trial"), {"per_trial", "per_arm"}) == "per_arm";
  }
  if (!jag && a.strength_scale != 1.0) {
    const double f = arm.holzbaur.arm.fes_force_scale * a.strength_scale;
    if (!(f > 0.0 && f <= 2.0))
      c.fail(p + ".strength_scale", "times arm.fes_force_scale must be in (0, 2]");
  }
  a.start_at_stimulation = r.string(p + ".initial_state", std::string("relaxed"), {"relaxed", "equilibrium"}) == "equilibrium";
  return a;
}

}  // namespace

std::vector<StudyTask> draw_tasks(int n, std::uint64_t seed, const Eigen::VectorXd& slo, const Eigen::VectorXd& shi,
                                  const Eigen::VectorXd& tlo, const Eigen::VectorXd& thi) {
  Rng rng(seed);
  std::vector<StudyTask> tasks;
  for (int i = 0; i < n; ++i) {
    StudyTask t{Eigen::VectorXd(slo.size()), Eigen::VectorXd(tlo.size())};
    for (Eigen::Index j = 0; j < slo.size(); ++j) t.start_deg[j] = slo[j] + (shi[j] - slo[j]) * uniform01(rng);
    for (Eigen::Index j = 0; j < tlo.size(); ++j) t.target_deg[j] = tlo[j] + (thi[j] - tlo[j]) * uniform01(rng);
    tasks.push_back(std::move(t));
  }
  return tasks;
}


// A controller's own run (docs/study.md, "Runs"): method, seeds, budget,
// cost and warm start; only the keys given are written to the effective config.
void read_controller_run(Reader& r, StudyConfig& s, std::size_t index) {
  const Config& c = r.config();
  StudyController& k = s.controllers[index];
  const std::string p = "controllers." + k.name;
  if (c.has(p + ".method")) k.method = r.string(p + ".method", std::nullopt, {"sa", "cmaes", "none"});
  const std::string method = k.method.empty() ? s.optimiser : k.method;
  if (c.has(p + ".seeds"))
    for (double seed : r.numbers(p + ".seeds", std::nullopt, 0, 0, 1e15)) {
      if (seed != std::floor(seed)) c.fail(p + ".seeds", "seeds must be whole numbers");
      k.seeds.push_back(static_cast<std::uint64_t>(seed));
    }
  if (c.has(p + ".max_evaluations")) k.max_evaluations = r.integer(p + ".max_evaluations", std::nullopt, 1, 1L << 40);
  for (const char* term : kCostTermNames) {
    const std::string key = p + ".cost." + term;
    if (c.has(key)) k.weights[term] = r.number(key, std::nullopt, -1e6, 1e6);
  }
  c.keys_of(p + ".cost");  // any other key is reported by reject_unknown
  if (c.has(p + ".warm_start_from")) {
    k.warm_start_from = r.string(p + ".warm_start_from", std::nullopt);
    bool earlier = false;
    for (std::size_t i = 0; i < index; ++i) earlier = earlier || s.controllers[i].name == k.warm_start_from;
    if (!earlier)
      c.fail(p + ".warm_start_from", "must name a controller optimised before '" + k.name +
                                         "' (controllers run in the order of study.controllers, default: by name)");
    for (std::size_t i = 0; i < index; ++i)
      if (s.controllers[i].name == k.warm_start_from && s.controllers[i].layout.rows != k.layout.rows)
        c.fail(p + ".warm_start_from", "controller '" + k.warm_start_from + "' has another number of rows");
  }
  k.warm_start_sigma = s.cmaes.initial_sigma;
  if (c.has(p + ".warm_start_sigma")) {
    if (k.warm_start_from.empty()) c.fail(p + ".warm_start_sigma", "needs warm_start_from");
    k.warm_start_sigma = r.number(p + ".warm_start_sigma", std::nullopt, 0.0, 1.0, true);
  }
  const int n = k.layout.dimension();
  if (method == "sa") {
    SimulatedAnnealingSettings sa = s.sa;
    if (k.max_evaluations > 0) sa.max_evaluations = k.max_evaluations;
    sa.speculation = std::max(1, s.sa_speculation);
    require_valid(c, sa, n);
  }
  if (method == "cmaes") {
    CmaesSettings cm = s.cmaes;
    if (k.max_evaluations > 0) cm.max_evaluations = k.max_evaluations;
    require_valid(c, cm, n, {{"max_evaluations", p + ".max_evaluations"}});
    if (!k.warm_start_from.empty()) {
      cm.initial_sigma = k.warm_start_sigma;
      require_valid(c, cm, n, {{"max_evaluations", p + ".max_evaluations"}, {"initial_sigma", p + ".warm_start_sigma"}});
    }
  }
}

StudyConfig read_study_config(const Config& c, const MuscleRegistry& registry) {
  StudyConfig s;
  Reader r(c, s.effective);
  s.arm = read_arm(r, registry);

  // [task] and [integrator]: every movement.
  s.trial = read_trial_settings(c);
  r.put("task", toml::table{{"duration_s", s.trial.simulation.duration_s},
                            {"initial_activation", s.trial.initial_activation},
                            {"success_band_deg", s.trial.success_band_deg}});
  r.put("integrator", integrator_table(s.trial.simulation));
  if (s.arm.model == "jagodnik2010")
    require_events_supported(c, s.arm.jagodnik.friction_law, s.trial.simulation, "arm.friction_model");

  s.training = read_tasks(r, "training", s.arm, nullptr);

  // study.controllers: the order the controllers run in (a warm start needs an earlier one).
  const std::vector<std::string> controller_tables = c.keys_of("controllers");
  if (controller_tables.empty()) c.fail("controllers", "needs at least one [controllers.NAME] table");
  const std::vector<std::string> names = c.has("study.controllers") ? r.strings("study.controllers", std::nullopt) : controller_tables;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(controller_tables.begin(), controller_tables.end(), names[i]) == controller_tables.end())
      c.fail("study.controllers", "'" + names[i] + "' has no [controllers." + names[i] + "] table");
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) != names.begin() + static_cast<std::ptrdiff_t>(i))
      c.fail("study.controllers", "'" + names[i] + "' is listed twice");
  }
  for (const std::string& t : controller_tables)
    if (std::find(names.begin(), names.end(), t) == names.end())
      c.fail("controllers." + t, "is not listed in study.controllers");
  for (const std::string& name : names) s.controllers.push_back(read_controller(r, name, s, registry));

  // [cost]: weights of the named terms; default Jagodnik's eq. (4) with W = 0.05 N^-1.
  bool any = false;
  for (const char* term : kCostTermNames) any = any || c.has(std::string("cost.") + term);
  for (const char* term : kCostTermNames) {
    const std::string key = std::string("cost.") + term;
    if (c.has(key)) {
      s.weights[term] = r.number(key, std::nullopt, -1e6, 1e6);
    } else if (!any && (std::string(term) == "error_deg" || std::string(term) == "effort_N")) {
      s.weights[term] = r.number(key, std::string(term) == "error_deg" ? 1.0 : 0.05, -1e6, 1e6);
    }
  }
  c.keys_of("cost");  // any other key under [cost] is reported by reject_unknown with the nearest term

  using R = Table4Reading;
  s.reading.steady_start = r.string("readings.ss_error_start", std::string("last_entry"), {"last_entry", "first_entry"}) == "first_entry"
                               ? R::SteadyStart::first_entry : R::SteadyStart::last_entry;
  s.reading.joints = r.string("readings.ss_error_joints", std::string("rms"), {"rms", "average"}) == "average"
                         ? R::JointCombination::average : R::JointCombination::rms;
  s.reading.failure = r.string("readings.failure_rule", std::string("outside_at_end"), {"outside_at_end", "never_within"}) == "never_within"
                          ? R::Failure::never_within : R::Failure::outside_at_end;

  s.optimiser = r.string("optimiser.method", std::string("cmaes"), {"sa", "cmaes", "none"});
  s.seeds.clear();
  for (double seed : r.numbers("optimiser.seeds", std::vector<double>{1}, 0, 0, 1e15)) {
    if (seed != std::floor(seed)) c.fail("optimiser.seeds", "seeds must be whole numbers");
    s.seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  s.threads = static_cast<int>(r.integer("optimiser.threads", 2, 1, 256));
  const std::string start_from = r.string("optimiser.start_gains_from", std::string(""));
  if (!start_from.empty()) {
    const StudyController* from = nullptr;
    for (const auto& k : s.controllers)
      if (k.name == start_from) from = &k;
    if (!from) c.fail("optimiser.start_gains_from", "is not one of the [controllers.NAME] tables");
    const Eigen::MatrixXd G0 = gains(from->layout, from->start);
    for (auto& k : s.controllers) {
      if (k.layout.rows != G0.rows())
        c.fail("optimiser.start_gains_from", "controller '" + k.name + "' has another number of rows");
      k.start = parameters_from_gains(k.layout, G0).cwiseMax(k.lower).cwiseMin(k.upper);
    }
  }
  s.sa = read_sa_settings(c);
  s.sa_speculation = static_cast<int>(r.integer("sa.speculation", 0, 0, 100000));
  s.cmaes = read_cmaes_settings(c);
  for (std::size_t i = 0; i < s.controllers.size(); ++i) read_controller_run(r, s, i);
  if (s.optimiser == "sa") r.put("sa", toml::table{{"initial_temperature", s.sa.initial_temperature}, {"rt", s.sa.rt},
                                                   {"ns", s.sa.ns}, {"nt", s.sa.nt}, {"min_temperature", s.sa.min_temperature},
                                                   {"max_evaluations", static_cast<int64_t>(s.sa.max_evaluations)},
                                                   {"checkpoint_every_s", s.sa.checkpoint.every_s}});
  if (s.optimiser == "cmaes") r.put("cmaes", toml::table{{"max_evaluations", static_cast<int64_t>(s.cmaes.max_evaluations)},
                                                         {"initial_sigma", s.cmaes.initial_sigma},
                                                         {"population_size", s.cmaes.population_size},
                                                         {"tolfun", s.cmaes.tolfun}, {"tolx", s.cmaes.tolx}});

  // Tests: [test_tasks] is the default task set of every [tests.NAME].
  const std::vector<StudyTask> test_tasks = c.has("test_tasks") ? read_tasks(r, "test_tasks", s.arm, nullptr) : s.training;
  const std::vector<std::string> tables = c.keys_of("tests");
  const std::vector<std::string> order = c.has("study.tests") ? r.strings("study.tests", std::nullopt) : tables;
  for (const std::string& name : order) {
    bool found = false;
    for (const auto& t : tables) found = found || t == name;
    if (!found && c.has("study.tests")) c.fail("study.tests", "'" + name + "' has no [tests." + name + "] table");
    for (const auto& t : s.tests)
      if (t.name == name) c.fail("study.tests", "'" + name + "' is listed twice");
    StudyTest t;
    t.name = name;
    t.tasks = read_tasks(r, "tests." + name + ".tasks", s.arm, &test_tasks);
    t.perturbation = read_perturbation(r, "tests." + name, s.arm);
    if (s.arm.model == "jagodnik2010" && t.perturbation.friction_model == "stick_slip")
      require_events_supported(c, FrictionLaw::stick_slip, s.trial.simulation, "tests." + name + ".friction_model");
    s.tests.push_back(std::move(t));
  }
  for (const auto& t : tables) {
    bool listed = false;
    for (const auto& o : order) listed = listed || o == t;
    if (!listed) c.fail("tests." + t, "is not listed in study.tests");
  }
  s.make_figures = r.boolean("study.plot", true);
  // [reference.CONTROLLER.TEST] QUANTITY = value: compared in reference.csv and the report.
  for (const std::string& k : c.keys_of("reference")) {
    if (std::none_of(s.controllers.begin(), s.controllers.end(), [&](const StudyController& x) { return x.name == k; }))
      c.fail("reference." + k, "names no [controllers." + k + "] table");
    for (const std::string& t : c.keys_of("reference." + k)) {
      const bool training = t == "training";
      if (!training && std::none_of(s.tests.begin(), s.tests.end(), [&](const StudyTest& x) { return x.name == t; }))
        c.fail("reference." + k + "." + t, "is neither \"training\" nor one of the tests");
      const std::vector<std::string> quantities =
          training ? std::vector<std::string>{"cost", "error_deg", "effort_N"}
                   : std::vector<std::string>{"mean_error_deg", "mean_ss_error_deg", "mean_effort_N", "failed"};
      for (const std::string& q : c.keys_of("reference." + k + "." + t)) {
        const std::string key = "reference." + k + "." + t + "." + q;
        if (std::find(quantities.begin(), quantities.end(), q) == quantities.end()) {
          std::string list;
          for (const auto& x : quantities) list += (list.empty() ? "" : ", ") + x;
          c.fail(key, "is not a quantity of " + std::string(training ? "the training tasks" : "a test") + " (" + list + ")");
        }
        s.references.push_back({k, t, q, r.number(key, std::nullopt, -1e12, 1e12)});
      }
    }
  }
  s.reference_tolerance_percent = r.number("study.reference_tolerance_percent", 0.0, 0.0, 1e6);
  c.reject_unknown();
  return s;
}

}  // namespace fesarm
