// Bad input to the config reader and to `fesarm simulate`: one clear message
// naming file, key and value; non-zero exit; no output that looks complete.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <stdlib.h>
#include <sys/stat.h>

#include "engine/atomic_file.h"
#include "engine/config_reader.h"
#include "engine/input_file.h"
#include "muscles/muscle_registry.h"
#include "studies/jagodnik2010/reach_config.h"
#include "studies/jagodnik2010/study.h"

using namespace fesarm;
namespace fs = std::filesystem;

namespace {

const char* kGains = R"(
[controller]
gains = [[-1,0,-0.2,0],[1,0,0.2,0],[-1,-1,-0.2,-0.2],[1,1,0.2,0.2],[0,1,0,0.2],[0,-1,0,-0.2]]
)";

std::string read_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  try {
    const Config c = Config::from_string(text, "bad.toml", sets);
    read_reach_setup(c, reg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A fresh directory per test (mkdtemp: unique across parallel ctest processes).
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "fesarm_test_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() { fs::remove_all(path); }
};

struct RunResult {
  int exit_code;
  std::string err;
};

RunResult run_fesarm(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(FESARM_BINARY) + " " + args + " > /dev/null 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), read_file(err.string())};
}

}  // namespace

TEST_CASE("a complete config reads and echoes every default", "[config]") {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  const Config c = Config::from_string(kGains, "ok.toml");
  const ReachSetup s = read_reach_setup(c, reg);
  CHECK(s.simulation.duration_s == 2.0);
  CHECK(s.simulation.integrator.method == "cvode");
  CHECK(s.start_deg[0] == 20.0);
  // The echoed effective config is itself a valid config giving the same setup.
  std::ostringstream eff;
  eff << effective_config(s, reg);
  const ReachSetup again = read_reach_setup(Config::from_string(eff.str(), "eff.toml"), reg);
  CHECK(again.gains == s.gains);
  CHECK(again.arm.muscle_constants.at("fl_width") == 0.56);
}

TEST_CASE("config errors name the file, the key and the value", "[config][bad-input]") {
  std::string e = read_error(std::string(kGains) + "[task]\nduraton_s = 2.0\n");
  CHECK_THAT(e, Catch::Contains("bad.toml") && Catch::Contains("unknown key 'task.duraton_s'") &&
                    Catch::Contains("line 5") && Catch::Contains("did you mean 'task.duration_s'"));

  e = read_error(std::string(kGains) + "[task]\nduration_s = \"long\"\n");
  CHECK_THAT(e, Catch::Contains("'task.duration_s'") && Catch::Contains("\"long\"") &&
                    Catch::Contains("must be a number"));

  e = read_error(std::string(kGains) + "[task]\nduration_s = -1.0\n");
  CHECK_THAT(e, Catch::Contains("'task.duration_s'") && Catch::Contains("= -1") &&
                    Catch::Contains("must be in (0, 600]"));

  e = read_error(std::string(kGains) + "[task]\nduration_s = nan\n");
  CHECK_THAT(e, Catch::Contains("'task.duration_s'") && Catch::Contains("nan") &&
                    Catch::Contains("finite"));

  e = read_error(std::string(kGains) + "[task]\nstart_deg = [20.0, inf]\n");
  CHECK_THAT(e, Catch::Contains("'task.start_deg'") && Catch::Contains("element 1"));

  e = read_error("[controller]\ntype = \"pd\"\n");
  CHECK_THAT(e, Catch::Contains("'controller.gains'") && Catch::Contains("missing"));

  e = read_error(std::string(kGains) + "[muscle]\nmodel = \"hill9\"\n");
  CHECK_THAT(e, Catch::Contains("'muscle.model'") && Catch::Contains("hill9") &&
                    Catch::Contains("mclean2003"));

  e = read_error(std::string(kGains) + "[muscle.constants]\nfl_widht = 0.6\n");
  CHECK_THAT(e, Catch::Contains("'muscle.constants.fl_widht'") && Catch::Contains("fl_width"));

  e = read_error(std::string(kGains) + "[muscle.constants]\ntendon_strain_at_fmax = 3.0\n");
  CHECK_THAT(e, Catch::Contains("tendon_strain_at_fmax") && Catch::Contains("= 3"));

  e = read_error(std::string(kGains) + "[arm.strength_scale]\nbicep = 0.5\n");
  CHECK_THAT(e, Catch::Contains("'arm.strength_scale.bicep'") && Catch::Contains("unknown muscle") &&
                    Catch::Contains("biceps"));

  e = read_error(std::string(kGains) + "[arm]\nmass_scale = 0\n");
  CHECK_THAT(e, Catch::Contains("'arm.mass_scale'") && Catch::Contains("(0, 100]"));

  e = read_error(std::string(kGains) + "[integrator]\nmethod = \"euler\"\n");
  CHECK_THAT(e, Catch::Contains("'integrator.method'") && Catch::Contains("cvode, ida"));
  CHECK_THAT(e, !Catch::Contains("did you mean"));  // nothing near "euler"

  e = read_error(std::string(kGains) + "[integrator]\nmethod = \"cvod\"\n");
  CHECK_THAT(e, Catch::Contains("'integrator.method'") && Catch::Contains("unknown value 'cvod'") &&
                    Catch::Contains("did you mean 'cvode'?"));

  e = read_error("[controller]\ngains = [[1,2],[3]]\n");
  CHECK_THAT(e, Catch::Contains("'controller.gains'") && Catch::Contains("6 rows"));

  e = read_error("[task\nduration_s = 1\n");
  CHECK_THAT(e, Catch::Contains("bad.toml") && Catch::Contains("line 1") && Catch::Contains("malformed"));
}

TEST_CASE("command-line overrides (--set) reach any key and their errors say so", "[config][bad-input]") {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  const Config c = Config::from_string(kGains, "ok.toml", {"task.duration_s=1.5", "integrator.method=ida"});
  const ReachSetup s = read_reach_setup(c, reg);
  CHECK(s.simulation.duration_s == 1.5);
  CHECK(s.simulation.integrator.method == "ida");

  std::string e = read_error(kGains, {"task.duration_s=-3"});
  CHECK_THAT(e, Catch::Contains("'task.duration_s'") && Catch::Contains("--set task.duration_s=-3"));
  e = read_error(kGains, {"task.durration_s=3"});
  CHECK_THAT(e, Catch::Contains("unknown key 'task.durration_s'") && Catch::Contains("--set"));
  e = read_error(kGains, {"novalue"});
  CHECK_THAT(e, Catch::Contains("--set 'novalue'") && Catch::Contains("section.key=value"));
}

TEST_CASE("fesarm simulate: bad input exits non-zero and leaves no complete-looking output",
          "[cli][bad-input]") {
  TempDir tmp;
  const fs::path out = tmp.path / "out";
  // missing file
  RunResult r = run_fesarm("simulate " + (tmp.path / "nope.toml").string() + " --out " + out.string(), tmp.path);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.err, Catch::Contains("nope.toml"));
  CHECK_FALSE(fs::exists(out / "summary.json"));

  // a typo in a key
  const fs::path cfg = tmp.path / "typo.toml";
  std::ofstream(cfg) << kGains << "[task]\ntarget_dg = [80, 80]\n";
  r = run_fesarm("simulate " + cfg.string() + " --out " + out.string(), tmp.path);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("typo.toml") && Catch::Contains("task.target_dg") &&
                        Catch::Contains("task.target_deg"));
  CHECK_FALSE(fs::exists(out / "summary.json"));

  // a good run, then a failing one into the same directory: the old summary goes
  const fs::path good = tmp.path / "good.toml";
  std::ofstream(good) << kGains << "[task]\nduration_s = 0.2\n";
  r = run_fesarm("simulate " + good.string() + " --out " + out.string(), tmp.path);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "timeseries.sto"));
  r = run_fesarm("simulate " + good.string() + " --out " + out.string() +
                     " --set integrator.max_steps=3",
                 tmp.path);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.err, Catch::Contains("CVODE") && Catch::Contains("CV_TOO_MUCH_WORK"));
  CHECK_FALSE(fs::exists(out / "summary.json"));
}

TEST_CASE("fesarm simulate: the effective config re-runs the same movement", "[cli]") {
  TempDir tmp;
  const fs::path cfg = tmp.path / "run.toml";
  std::ofstream(cfg) << kGains << "[task]\nduration_s = 0.5\nstart_deg = [30, 70]\ntarget_deg = [60, 40]\n";
  REQUIRE(run_fesarm("simulate " + cfg.string() + " --out " + (tmp.path / "a").string(), tmp.path).exit_code == 0);
  REQUIRE(run_fesarm("simulate " + (tmp.path / "a" / "effective_config.toml").string() + " --out " +
                         (tmp.path / "b").string(),
                     tmp.path)
              .exit_code == 0);
  CHECK(read_file((tmp.path / "a" / "timeseries.csv").string()) ==
        read_file((tmp.path / "b" / "timeseries.csv").string()));
  const std::string sto = read_file((tmp.path / "a" / "timeseries.sto").string());
  CHECK_THAT(sto, Catch::StartsWith("fesarm_jagodnik2010_reach\nversion=1\nnRows=501\n") &&
                      Catch::Contains("inDegrees=no\nendheader\ntime\tshoulder_angle"));
}

TEST_CASE("study config: string-array keys are checked against their allowed values", "[config][bad-input]") {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  auto error = [&](const std::string& text) {
    try {
      read_jagodnik2010_study_config(Config::from_string(text, "study.toml"), reg);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error("[study]\ncontrollers = [\"2\", \"12\"]\n"),
             Catch::Contains("'study.controllers'") && Catch::Contains("'12'") && Catch::Contains("24, 16, 2"));
  CHECK_THAT(error("[evaluation]\ntests = [\"generality\", \"robustnes\"]\n"),
             Catch::Contains("'evaluation.tests'") && Catch::Contains("element 1: unknown value 'robustnes'") &&
                 Catch::Contains("did you mean 'robustness'?"));
  CHECK_THAT(error("[study]\ncontrollers = []\n"), Catch::Contains("non-empty"));
  CHECK_THAT(error("[evaluation]\ntests = [\"generality\", 3]\n"),
             Catch::Contains("'evaluation.tests'") && Catch::Contains("element 1"));
  const auto cfg = read_jagodnik2010_study_config(
      Config::from_string("[study]\ncontrollers = [\"16\", \"24\"]\n", "ok.toml"), reg);
  CHECK(cfg.controllers == std::vector<std::string>{"16", "24"});
  CHECK(cfg.tests.size() == 4);  // default: all four tests
}

TEST_CASE("recruitment curve keys: range errors, round trip, absent at the default", "[config][recruitment]") {
  const std::string bad = read_error(std::string(kGains) + "[muscle]\nrecruitment_threshold = 1.5\n");
  CHECK_THAT(bad, Catch::Contains("bad.toml") && Catch::Contains("muscle.recruitment_threshold") &&
                      Catch::Contains("1.5"));
  CHECK_THAT(read_error(std::string(kGains) + "[muscle]\nrecruitment_exponent = -1\n"),
             Catch::Contains("muscle.recruitment_exponent"));

  MuscleRegistry reg;
  register_builtin_muscles(reg);
  // The default writes no recruitment key: study checkpoints' problem.toml
  // files made before the option existed must still match.
  const ReachSetup plain = read_reach_setup(Config::from_string(kGains, "ok.toml"), reg);
  CHECK_FALSE(muscle_table(plain.arm, reg).contains("recruitment_threshold"));
  const ReachSetup set = read_reach_setup(
      Config::from_string(kGains, "ok.toml", {"muscle.recruitment_threshold=0.03", "muscle.recruitment_exponent=1.25"}), reg);
  CHECK(set.arm.recruitment.threshold == 0.03);
  CHECK(set.arm.recruitment.exponent == 1.25);
  std::ostringstream eff;
  eff << effective_config(set, reg);
  const ReachSetup again = read_reach_setup(Config::from_string(eff.str(), "eff.toml"), reg);
  CHECK(again.arm.recruitment.threshold == 0.03);
  CHECK(again.arm.recruitment.exponent == 1.25);
}

TEST_CASE("input files: only regular files within the size limit are read, never blocking", "[config][bad-input]") {
  TempDir tmp;
  const std::string file = (tmp.path / "a.toml").string(), fifo = (tmp.path / "p.fifo").string();
  write_file_atomically(file, "x = 1\n");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  CHECK(read_regular_file(file) == "x = 1\n");
  CHECK_THROWS_WITH(read_regular_file(tmp.path.string()), Catch::Contains("is a directory, not a regular file"));
  CHECK_THROWS_WITH(read_regular_file(fifo), Catch::Contains("is a FIFO (named pipe), not a regular file"));
  CHECK_THROWS_WITH(read_regular_file("/dev/zero"), Catch::Contains("is a character device"));
  CHECK_THROWS_WITH(read_regular_file(file, 3), Catch::Contains("is 6 bytes; at most 3 are read"));
  CHECK_THROWS_WITH(read_regular_file(""), Catch::Contains("the path is empty"));
  CHECK_THROWS_WITH(Config::from_file(fifo), Catch::Contains("config '" + fifo + "': cannot read file: is a FIFO"));
}
