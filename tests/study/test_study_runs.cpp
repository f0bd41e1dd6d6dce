// `fesarm study` end to end on shrunken configs (short movements, few tasks,
// small budgets): the Jagodnik config equals `fesarm jagodnik2010`, results
// do not depend on the thread count, a killed run resumes bit-identically,
// and the Holzbaur arm runs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "engine/atomic_file.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;

namespace {

const std::string kShrink =
    " --set task.duration_s=0.25 --set cmaes.max_evaluations=12 --set evaluation.tasks=5"
    " --set figures.p_only_comparison=false --set figures.pid_comparison=false"
    " --set figures.low_weight_per_N=0 --set figures.plot=false";
const std::string kShrinkStudy =
    " --set task.duration_s=0.25 --set cmaes.max_evaluations=12 --set test_tasks.count=5 --set study.plot=false";

int run(const std::string& args) {
  return fesarm::test::exit_code(std::string(FESARM_BINARY) + " " + args + " > /dev/null 2>&1");
}

// results_exact.csv: "controller,test,quantity" -> value.
std::map<std::string, double> results(const std::string& dir) {
  std::istringstream in(fesarm::read_file(dir + "/results_exact.csv"));
  std::map<std::string, double> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto c = line.rfind(',');
    out[line.substr(0, c)] = std::stod(line.substr(c + 1));
  }
  return out;
}

}  // namespace

TEST_CASE("the Jagodnik quick config as a study gives today's Table 3/4 of fesarm jagodnik2010", "[study][jagodnik]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_jag");
  const std::string src = FESARM_SOURCE_DIR;
  REQUIRE(run("jagodnik2010 " + src + "/configs/jagodnik2010_quick.toml --out " + dir + "/jag" + kShrink) == 0);
  REQUIRE(run("study " + src + "/configs/study_jagodnik2010_quick.toml --out " + dir + "/gen" + kShrinkStudy) == 0);
  const auto a = results(dir + "/jag"), b = results(dir + "/gen");
  REQUIRE(a.size() == 3 + 4 * 4);  // Table 3: cost, error, effort; Table 4: 4 quantities x 4 tests
  REQUIRE(b.size() == a.size());
  for (const auto& [key, v] : a) {
    INFO(key << ": jagodnik2010 " << v << ", study " << b.at(key));
    if (std::isnan(v)) {
      CHECK(std::isnan(b.at(key)));
    } else {
      CHECK(std::fabs(b.at(key) - v) <= 1e-9 * std::fabs(v));
    }
  }
  CHECK(fs::exists(dir + "/gen/effective_config.toml"));
  CHECK(fs::exists(dir + "/gen/report.md"));
}

TEST_CASE("a study gives the same results on 1 and 2 threads and resumes after SIGTERM bit-identically",
          "[study][determinism][resume]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_det");
  const std::string cfg = std::string(FESARM_SOURCE_DIR) + "/configs/study_jagodnik2010_quick.toml";
  const std::string s2 = " --set task.duration_s=0.2 --set cmaes.max_evaluations=18 --set test_tasks.count=3"
                         " --set study.plot=false";
  REQUIRE(run("study " + cfg + " --out " + dir + "/t1 --set optimiser.threads=1" + s2) == 0);
  REQUIRE(run("study " + cfg + " --out " + dir + "/t2 --set optimiser.threads=2" + s2) == 0);
  CHECK(fesarm::read_file(dir + "/t1/results_exact.csv") == fesarm::read_file(dir + "/t2/results_exact.csv"));
  CHECK(fesarm::read_file(dir + "/t1/gains.csv") == fesarm::read_file(dir + "/t2/gains.csv"));
  // Killed once the first checkpoint exists, then resumed with the same command.
  const std::string out = dir + "/k";
  std::vector<std::string> argv{FESARM_BINARY, "study", cfg, "--out", out};
  std::istringstream words(s2);
  for (std::string w; words >> w;) argv.push_back(w);
  argv.push_back("--set");
  argv.push_back("optimiser.threads=2");
  fesarm::test::run_until_then_signal(
      argv, [&] { return fs::exists(out + "/checkpoints/2_cmaes_seed1.ckpt"); }, SIGTERM, 20000, 1500);
  CHECK_FALSE(fs::exists(out + "/report.md"));
  REQUIRE(run("study " + cfg + " --out " + out + " --set optimiser.threads=2" + s2) == 0);
  CHECK(fesarm::read_file(out + "/results_exact.csv") == fesarm::read_file(dir + "/t2/results_exact.csv"));
  CHECK(fesarm::read_file(out + "/optimisation_runs.csv").find(",true,") != std::string::npos);  // resumed
}

TEST_CASE("effective_config.toml repeats a study - simulated annealing on 1 and 2 threads agrees", "[study][sa]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_sa");
  const std::string cfg = std::string(FESARM_SOURCE_DIR) + "/configs/study_jagodnik2010_quick.toml";
  const std::string s2 = " --set task.duration_s=0.2 --set cmaes.max_evaluations=6 --set test_tasks.count=2"
                         " --set study.plot=false";
  REQUIRE(run("study " + cfg + " --out " + dir + "/t1" + s2) == 0);
  // effective_config.toml repeats the study.
  REQUIRE(run("study " + dir + "/t1/effective_config.toml --out " + dir + "/again") == 0);
  CHECK(fesarm::read_file(dir + "/again/results_exact.csv") == fesarm::read_file(dir + "/t1/results_exact.csv"));
  // Simulated annealing, too (its movements in parallel within an evaluation).
  const std::string sa = s2 + " --set optimiser.method=sa --set sa.max_evaluations=6";
  REQUIRE(run("study " + cfg + " --out " + dir + "/sa1 --set optimiser.threads=1" + sa) == 0);
  REQUIRE(run("study " + cfg + " --out " + dir + "/sa2 --set optimiser.threads=2" + sa) == 0);
  CHECK(fesarm::read_file(dir + "/sa1/results_exact.csv") == fesarm::read_file(dir + "/sa2/results_exact.csv"));
  CHECK(fesarm::read_file(dir + "/sa1/optimisation_runs.csv").find(",sa,1,") != std::string::npos);

}

TEST_CASE("a Holzbaur study: the moment-arm PD layout evaluated on a listed reach under gravity", "[study][holzbaur][slow]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_holz");
  fesarm::write_file_atomically(dir + "/h.toml", R"(
[arm]
model = "holzbaur2005"
[task]
duration_s = 0.05
[integrator]
output_interval_s = 0.005
[training]
kind = "listed"
start_deg = [[0.0, 15.0, 0.0, 20.0, 0.0]]
target_deg = [[60.0, 50.0, -20.0, 80.0, 0.0]]
[controllers.pd]
layout = "moment_arm"
lower = [0.0, 0.0]
upper = [10.0, 2.0]
start = [4.0, 0.4]
[cost]
final_error_deg = 1.0
peak_activation = 0.5
[optimiser]
method = "none"
[study]
plot = false
[tests.light]
mass_scale = 0.5
)");
  REQUIRE(run("study " + dir + "/h.toml --out " + dir + "/out") == 0);
  const std::string t = fesarm::read_file(dir + "/out/training.csv");
  CHECK(t.find("pd,") != std::string::npos);
  const std::string g = fesarm::read_file(dir + "/out/gains.csv");
  CHECK(std::count(g.begin(), g.end(), '\n') == 1 + 16);  // Liao's 16 FES muscles
  const std::string tests = fesarm::read_file(dir + "/out/tests.csv");
  CHECK(tests.find("pd,light,1,") != std::string::npos);
}

TEST_CASE("the protocol of fesarm jagodnik2010 as a study config: the same runs, checkpoints and Table 3/4",
          "[study][jagodnik][runs]") {
  // Structures in turn with a warm start, P-only, PID warm-started from the
  // 2-parameter optimum, too-low W: configs/study_jagodnik2010_protocol.toml.
  const std::string dir = fesarm::test::make_temp_dir("fesarm_study_protocol");
  const std::string src = FESARM_SOURCE_DIR;
  fesarm::write_file_atomically(dir + "/jag.toml", R"(
[study]
controllers = ["2", "16"]
optimiser = "cmaes"
seeds = [1, 2]
warm_start = true
threads = 2
[task]
duration_s = 0.25
[cmaes]
max_evaluations = 12
initial_sigma = 0.1
[evaluation]
tasks = 5
[figures]
extra_run_evaluations = 8
plot = false
)");
  REQUIRE(run("jagodnik2010 " + dir + "/jag.toml --out " + dir + "/jag") == 0);
  REQUIRE(run("study " + src + "/configs/study_jagodnik2010_protocol.toml --out " + dir + "/gen" +
              " --set task.duration_s=0.25 --set cmaes.max_evaluations=12 --set test_tasks.count=5 --set study.plot=false"
              " --set controllers.p_only.max_evaluations=8 --set controllers.pid.max_evaluations=8"
              " --set controllers.low_weight.max_evaluations=8 --set optimiser.seeds=[1,2]") == 0);
  // Every optimiser state equal (the checkpoints differ only in the problem's name and so the checksum).
  auto state = [](const std::string& path) {
    std::istringstream in(fesarm::read_file(path));
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("fingerprint.problem_name", 0) != 0 && line.rfind("checksum", 0) != 0) out += line + "\n";
    return out;
  };
  for (const char* run : {"2_cmaes_seed1", "2_cmaes_seed2", "16_cmaes_seed1", "16_cmaes_seed2", "p_only_cmaes_seed1",
                          "pid_cmaes_seed1", "low_weight_cmaes_seed1"}) {
    INFO(run);
    const std::string a = state(dir + "/jag/checkpoints/" + run + ".ckpt");
    CHECK(a.find("state.best_x") != std::string::npos);
    CHECK(a == state(dir + "/gen/checkpoints/" + run + ".ckpt"));
  }
  // Seed agreement of the structures: the same rows (the built-in one adds the paper's column).
  auto rows = [](const std::string& path, bool drop_last) {
    std::istringstream in(fesarm::read_file(path));
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("2,", 0) == 0 || line.rfind("16,", 0) == 0)
        out += (drop_last ? line.substr(0, line.rfind(',')) : line) + "\n";
    return out;
  };
  CHECK(rows(dir + "/jag/seed_agreement.csv", true).size() > 40);
  CHECK(rows(dir + "/jag/seed_agreement.csv", true) == rows(dir + "/gen/seed_agreement.csv", false));
  // Table 3 and 4 of the structures, bit for bit.
  const auto a = results(dir + "/jag"), b = results(dir + "/gen");
  REQUIRE(a.size() == 2 * (3 + 4 * 4));
  for (const auto& [key, v] : a) {
    INFO(key);
    REQUIRE(b.count(key));
    CHECK((std::isnan(v) ? std::isnan(b.at(key)) : b.at(key) == v));
  }
}
