// The generic study's parts: gain layouts (the Jagodnik structures as
// layouts), task draws, cost terms, and strict config validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>

#include "engine/atomic_file.h"
#include "studies/jagodnik2010/controller_structure.h"
#include "studies/jagodnik2010/reaching_tasks.h"
#include "studies/study/cost_terms.h"
#include "studies/study/gain_layout.h"
#include "studies/study/study_config.h"
#include "tests/support/cli_process.h"

using namespace fesarm;

TEST_CASE("Jagodnik structures as gain layouts give the same G and start point, bit for bit", "[study][layout]") {
  for (const std::string name : {"24", "16", "2", "p1", "pid"}) {
    const GainStructure s = gain_structure_from_string(name);
    const GainLayout l = jagodnik_layout(name);
    REQUIRE(l.dimension() == parameter_count(s));
    Eigen::VectorXd p(l.dimension());
    for (int k = 0; k < p.size(); ++k) p[k] = 0.37 * (k + 1) - 1.1;
    const Eigen::MatrixXd a = gains(l, p), b = gain_matrix(s, p);
    REQUIRE(a.rows() == b.rows());
    REQUIRE(a.cols() == b.cols());
    for (Eigen::Index r = 0; r < a.rows(); ++r)
      for (Eigen::Index c = 0; c < a.cols(); ++c) CHECK(a(r, c) == b(r, c));  // -0 == 0 for the zero entries
    // The study's start: the projection of the 2-structure's (1, 0.2) gains.
    Eigen::VectorXd kpkd(2);
    kpkd << 1.0, 0.2;
    const Eigen::MatrixXd G0 = gain_matrix(GainStructure::shared2, kpkd);
    const Eigen::VectorXd x_layout = parameters_from_gains(l, G0), x_jag = parameters_from_gains(s, G0);
    REQUIRE(x_layout.size() == x_jag.size());
    for (Eigen::Index k = 0; k < x_jag.size(); ++k) CHECK(x_layout[k] == x_jag[k]);
  }
}

TEST_CASE("explicit layouts: shared names, fixed entries, zeros - errors name the entry", "[study][layout][bad-input]") {
  const GainLayout l = parse_layout({"-Kp 0.5 2*Kd 0", "0 +Kp 0 -0.5*Kd"}, {"Kp", "Kd"});
  REQUIRE(l.rows == 2);
  REQUIRE(l.cols == 4);
  Eigen::VectorXd p(2);
  p << 3.0, 4.0;
  Eigen::MatrixXd expected(2, 4);
  expected << -3.0, 0.5, 8.0, 0.0, 0.0, 3.0, 0.0, -2.0;
  CHECK(gains(l, p) == expected);
  const Eigen::VectorXd back = parameters_from_gains(l, expected);
  CHECK(back[0] == 3.0);
  CHECK(back[1] == 4.0);
  CHECK_THROWS_WITH(parse_layout({"Kp Kx"}, {"Kp"}), Catch::Contains("row 0 entry 1 'Kx'"));
  CHECK_THROWS_WITH(parse_layout({"Kp 0", "Kp"}, {"Kp"}), Catch::Contains("row 1 has 1 entries"));
  CHECK_THROWS_WITH(parse_layout({"Kp 0"}, {"Kp", "Kd"}), Catch::Contains("'Kd' appears in no entry"));
  CHECK_THROWS_WITH(parse_layout({"x*Kp"}, {"Kp"}), Catch::Contains("coefficient 'x'"));

  Eigen::MatrixXd R(2, 2);
  R << 1.0, -0.5, 0.0, 1.0;
  const GainLayout shared = moment_arm_layout(R, false, false, {"a", "b"});
  CHECK(shared.parameters == std::vector<std::string>{"Kp", "Kd"});
  const GainLayout per = moment_arm_layout(R, true, true, {"a", "b"});
  CHECK(per.dimension() == 6);
  Eigen::VectorXd q(6);
  q << 1, 2, 3, 4, 5, 6;
  const Eigen::MatrixXd G = gains(per, q);
  CHECK(G(0, 1) == 1.0);    // -R(0,1) Kp_b
  CHECK(G(0, 2) == -3.0);   // -R(0,0) Kd_a
  CHECK(G(1, 0) == 0.0);    // no moment arm: zero
  CHECK(G(1, 5) == -6.0);   // -R(1,1) Ki_b
}

TEST_CASE("random task draws reproduce the Jagodnik random tasks", "[study][tasks]") {
  const auto a = random_tasks(50, 2010);
  const auto b = draw_tasks(50, 2010, Eigen::Vector2d(20, 20), Eigen::Vector2d(80, 80), Eigen::Vector2d(20, 20),
                            Eigen::Vector2d(80, 80));
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(Eigen::VectorXd(a[i].start_deg) == b[i].start_deg);
    CHECK(Eigen::VectorXd(a[i].target_deg) == b[i].target_deg);
  }
}

TEST_CASE("cost terms: eq. (4) weights reproduce pooled_cost - the other terms on known movements", "[study][cost]") {
  std::vector<StudyTrial> trials(2);
  for (int i = 0; i < 2; ++i) {
    ReachingMetrics& m = trials[i].outcome.metrics;
    m.duration_s = 2.0;
    m.num_joints = 2;
    m.num_muscles = 6;
    m.squared_error_integral_deg2s = 100.0 * (i + 1);
    m.squared_force_integral_N2s = 5e4 * (i + 2);
    m.final_error_deg[0] = 3.0;
    m.final_error_deg[1] = 4.0 * i;
    m.failed = i == 1;
    m.steady_state_start_s = i == 0 ? 1.0 : -1.0;
    m.steady_state_squared_error_integral_deg2s = 2.0;
    trials[i].extra = {0.2 + 0.4 * i, 0.5 * (i + 1), 2.0};
  }
  std::vector<TrialOutcome> outcomes{trials[0].outcome, trials[1].outcome};
  const PooledCost pc = pooled_cost(outcomes, 0.05);
  const Table4Reading reading;
  CHECK(weighted_cost(trials, {{"error_deg", 1.0}, {"effort_N", 0.05}}, reading) == pc.cost);
  const auto t = cost_terms(trials, reading);
  CHECK(t.at("error_deg") == pc.error_deg);
  // SS: trial 0 sqrt(2 / (2 * 1)) = 1; trial 1 has none: its eq. (5) error sqrt(200 / 4).
  CHECK(t.at("steady_state_error_deg") == Approx(0.5 * (1.0 + std::sqrt(50.0))));
  CHECK(t.at("final_error_deg") == Approx(0.5 * (std::sqrt(4.5) + std::sqrt(12.5))));
  CHECK(t.at("peak_activation") == Approx(0.4));
  CHECK(t.at("time_in_band") == Approx(0.375));
  CHECK(weighted_cost(trials, {{"final_error_deg", 2.0}, {"time_in_band", -1.0}}, reading) ==
        Approx(2.0 * t.at("final_error_deg") - t.at("time_in_band")));
  trials[1].outcome.integrated = false;
  CHECK(std::isinf(weighted_cost(trials, {{"error_deg", 1.0}}, reading)));
}

namespace {
// Runs `fesarm study` on a config text; returns the exit code, stderr in `err`.
int run_study_text(const std::string& text, std::string& err, const std::string& extra = "") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_cfg");
  write_file_atomically(dir + "/bad.toml", text);
  const int rc = fesarm::test::exit_code(std::string(FESARM_BINARY) + " study " + dir + "/bad.toml --out " + dir +
                                         "/out " + extra + " > /dev/null 2> " + dir + "/err.txt");
  err = read_file(dir + "/err.txt");
  return rc;
}
const char* kSmall = R"(
[arm]
model = "jagodnik2010"
[task]
duration_s = 0.2
[controllers.pd]
layout = "jagodnik2010_2"
start = [1.0, 0.2]
[optimiser]
method = "none"
[study]
plot = false
)";
}  // namespace

TEST_CASE("study config: unknown key and bad values exit 2 naming file, key and value", "[study][bad-input]") {
  std::string err;
  CHECK(run_study_text(std::string(kSmall) + "[cost]\neror_deg = 1.0\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("bad.toml") && Catch::Contains("cost.eror_deg") &&
                      Catch::Contains("did you mean 'cost.error_deg'"));
  CHECK(run_study_text(std::string(kSmall) + "[cost]\nerror_deg = \"one\"\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("cost.error_deg") && Catch::Contains("one"));
  CHECK(run_study_text(kSmall, err, "--set controllers.pd.start=[3.0,0.2]") == 2);
  CHECK_THAT(err, Catch::Contains("controllers.pd.start") && Catch::Contains("outside [lower, upper]"));
  CHECK(run_study_text(kSmall, err, "--set controllers.pd.layout=jagodnik2010_3") == 2);
  CHECK_THAT(err, Catch::Contains("controllers.pd.layout") && Catch::Contains("jagodnik2010_3"));
  CHECK(run_study_text(std::string(kSmall) + "[controllers.x]\nlayout = \"explicit\"\nparameters = [\"K\"]\n"
                                             "gains = [\"K 0 0 Q\"]\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.x.gains") && Catch::Contains("'Q'"));
  CHECK(run_study_text(std::string(kSmall) + "[tests.t]\nmass_scale = -2\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("tests.t.mass_scale") && Catch::Contains("-2"));
  CHECK(run_study_text(std::string(kSmall) + "[test_tasks]\nkind = \"random\"\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("test_tasks.count"));
  CHECK(run_study_text(std::string(kSmall) + "[training]\nkind = \"listed\"\nstart_deg = [[20, 20]]\ntarget_deg = [[80, 80], [20, 80]]\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("training.target_deg"));
  CHECK(run_study_text(std::string(kSmall) + "[sa]\nspeculation_mode = \"bushy\"\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("bad.toml") && Catch::Contains("sa.speculation_mode") && Catch::Contains("bushy"));
}

TEST_CASE("study config: a controller's own run keys and the run order are validated naming key and value",
          "[study][bad-input][runs]") {
  std::string err;
  const std::string two = std::string(kSmall) + "[controllers.b]\nlayout = \"jagodnik2010_16\"\n";
  CHECK(run_study_text(two + "warm_start_from = \"pd\"\n", err) == 2);  // "b" runs before "pd" by name
  CHECK_THAT(err, Catch::Contains("controllers.b.warm_start_from") && Catch::Contains("pd") &&
                      Catch::Contains("optimised before"));
  CHECK(run_study_text(two + "warm_start_from = \"pd\"\n", err, "--set 'study.controllers=[\"pd\",\"b\"]'") == 0);
  CHECK(run_study_text(two, err, "--set 'study.controllers=[\"pd\"]'") == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b") && Catch::Contains("not listed in study.controllers"));
  CHECK(run_study_text(two, err, "--set 'study.controllers=[\"pd\",\"b\",\"pd\"]'") == 2);
  CHECK_THAT(err, Catch::Contains("study.controllers") && Catch::Contains("listed twice"));
  CHECK(run_study_text(two, err, "--set 'study.controllers=[\"pd\",\"c\"]'") == 2);
  CHECK_THAT(err, Catch::Contains("study.controllers") && Catch::Contains("'c' has no [controllers.c] table"));
  CHECK(run_study_text(two + "method = \"ga\"\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b.method") && Catch::Contains("ga"));
  CHECK(run_study_text(two + "warm_start_sigma = 0.1\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b.warm_start_sigma") && Catch::Contains("needs warm_start_from"));
  CHECK(run_study_text(two + "seeds = [1.5]\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b.seeds") && Catch::Contains("whole numbers"));
  CHECK(run_study_text(two + "cost.eror_deg = 1.0\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b.cost.eror_deg"));
  CHECK(run_study_text(two + "method = \"cmaes\"\nmax_evaluations = 0\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("controllers.b.max_evaluations") && Catch::Contains("0"));
}

TEST_CASE("Jagodnik layouts keep the structures' signed zeros: G and the projection bit for bit", "[study][layout]") {
  for (const std::string s : {"24", "16", "2", "p1", "pid"}) {
    const GainStructure g = gain_structure_from_string(s);
    const GainLayout l = jagodnik_layout(s);
    for (double sign : {1.0, -1.0}) {
      Eigen::VectorXd p = Eigen::VectorXd::LinSpaced(parameter_count(g), 0.3, 1.1) * sign;
      p[0] = sign > 0 ? -0.0 : 0.0;  // a zero gain of either sign
      const Eigen::MatrixXd a = gain_matrix(g, p), b = gains(l, p);
      REQUIRE(a.size() == b.size());
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        INFO("structure " << s << " entry " << i << ": " << a.data()[i] << " vs " << b.data()[i] << ", p = " << p.transpose());
        CHECK(std::signbit(a.data()[i]) == std::signbit(b.data()[i]));
        CHECK(a.data()[i] == b.data()[i]);
      }
      const Eigen::VectorXd pa = parameters_from_gains(g, a), pb = parameters_from_gains(l, a);
      for (Eigen::Index i = 0; i < pa.size(); ++i) {
        INFO("structure " << s << " parameter " << i);
        CHECK(pa[i] == pb[i]);
        if (s == "24" || s == "16") CHECK(std::signbit(pa[i]) == std::signbit(pb[i]));
      }
    }
  }
}

TEST_CASE("reference values: compared in reference.csv with met/missed; a bad reference names its key",
          "[study][reference][bad-input]") {
  std::string err;
  const std::string cfg = std::string(kSmall) + "reference_tolerance_percent = 5\n[reference.pd.training]\ncost = 14.5\n";
  CHECK(run_study_text(cfg + "effort = 3\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("reference.pd.training.effort") && Catch::Contains("effort_N"));
  CHECK(run_study_text(cfg + "[reference.pid.training]\ncost = 1\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("reference.pid") && Catch::Contains("no [controllers.pid]"));
  CHECK(run_study_text(cfg + "[reference.pd.walk]\nmean_error_deg = 1\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("reference.pd.walk") && Catch::Contains("training"));
  // A run: the study's value from results_exact.csv beside the reference, judged.
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_ref");
  write_file_atomically(dir + "/ok.toml", cfg);
  REQUIRE(fesarm::test::exit_code(std::string(FESARM_BINARY) + " study " + dir + "/ok.toml --out " + dir +
                                  "/out > /dev/null 2>&1") == 0);
  const std::string results = read_file(dir + "/out/results_exact.csv");
  const auto at = results.find("pd,training,cost,");
  REQUIRE(at != std::string::npos);
  const std::string value = results.substr(at + 17, results.find('\n', at) - at - 17);
  const double v = std::stod(value), d = 100.0 * (v - 14.5) / 14.5;
  const std::string ref = read_file(dir + "/out/reference.csv");
  CHECK_THAT(ref, Catch::StartsWith("controller,test,quantity,reference,study,difference_percent,met\n"));
  CHECK_THAT(ref, Catch::Contains("pd,training,cost,14.5," + value + ","));
  CHECK_THAT(ref, Catch::EndsWith(std::string(std::fabs(d) <= 5 ? "true" : "false") + "\n"));
  CHECK_THAT(read_file(dir + "/out/report.md"), Catch::Contains("## Reference values"));
}
