// The study command survives kill -9 and SIGTERM at any moment: re-running
// the same command resumes from the checkpoints and ends with the same
// tables, bit for bit, as an uninterrupted run.
#include <catch2/catch.hpp>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/atomic_file.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;

namespace {

// A shrunken study: short movements, few tasks, small budgets (seconds).
const char* kStudy = R"(
[study]
controllers = ["2", "16"]
optimiser = "cmaes"
seeds = [1, 2]
threads = 2
[task]
duration_s = 0.25
[cmaes]
max_evaluations = 24
[evaluation]
tasks = 6
tests = ["generality", "robustness"]
[figures]
p_only_comparison = false
low_weight_per_N = 0
plot = false
)";

std::string make_tmp() { return fesarm::test::make_temp_dir("fesarm_resume"); }

int run_to_end(const std::string& cfg, const std::string& out) {
  return fesarm::test::exit_code(std::string(FESARM_BINARY) + " jagodnik2010 " + cfg + " --out " + out +
                                 " > /dev/null 2>&1");
}

int checkpoint_count(const std::string& out) {
  int n = 0;
  if (fs::exists(out + "/checkpoints"))
    for (const auto& e : fs::directory_iterator(out + "/checkpoints"))
      if (e.path().extension() == ".ckpt") ++n;
  return n;
}

// Start the study, wait until it has written `checkpoints` checkpoint files
// (plus `delay_ms`, to land mid-generation), kill it with `sig`, reap it.
void run_and_kill(const std::string& cfg, const std::string& out, int sig, int checkpoints, int delay_ms) {
  fesarm::test::run_until_then_signal(
      {FESARM_BINARY, "jagodnik2010", cfg, "--out", out},
      [&] {
        if (checkpoint_count(out) < checkpoints) return false;
        ::usleep(static_cast<useconds_t>(delay_ms) * 1000);
        return true;
      },
      sig, 50000, 1200);
}

}  // namespace

TEST_CASE("the study resumes after kill -9, SIGTERM and SIGINT with identical results", "[jagodnik][resume]") {
  const std::string dir = make_tmp();
  const std::string cfg = dir + "/study.toml";
  std::ofstream(cfg) << kStudy;
  REQUIRE(run_to_end(cfg, dir + "/straight") == 0);
  const std::string t3 = fesarm::read_file(dir + "/straight/table3.csv");
  const std::string t4 = fesarm::read_file(dir + "/straight/table4.csv");
  const std::string gains = fesarm::read_file(dir + "/straight/gains.csv");
  const std::string agreement = fesarm::read_file(dir + "/straight/seed_agreement.csv");
  // Two seeds per controller: the report compares them (Jagodnik 2010 §3.1).
  CHECK_THAT(fesarm::read_file(dir + "/straight/report.md"), Catch::Contains("## Seed agreement"));

  int k = 0;
  for (int sig : {SIGKILL, SIGTERM, SIGINT}) {
    const std::string out = dir + "/killed" + std::to_string(k++);
    run_and_kill(cfg, out, sig, 1, 150);  // inside the first optimisation
    run_and_kill(cfg, out, sig, 3, 300);  // inside the third
    CHECK_FALSE(fs::exists(out + "/report.md"));  // not finished yet
    REQUIRE(run_to_end(cfg, out) == 0);
    INFO("signal " << sig);
    // Work done before the kills was kept: some run continued from a checkpoint.
    CHECK_THAT(fesarm::read_file(out + "/optimisation_runs.csv"), Catch::Contains(",true,"));
    CHECK(fesarm::read_file(out + "/table3.csv") == t3);
    CHECK(fesarm::read_file(out + "/table4.csv") == t4);
    CHECK(fesarm::read_file(out + "/gains.csv") == gains);
    CHECK(fesarm::read_file(out + "/seed_agreement.csv") == agreement);
  }
  // A second process on the same output directory is refused while the first runs.
  {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::freopen("/dev/null", "w", stdout);
      ::freopen("/dev/null", "w", stderr);
      const std::string out = dir + "/busy";
      ::execl(FESARM_BINARY, FESARM_BINARY, "jagodnik2010", cfg.c_str(), "--out", out.c_str(), (char*)nullptr);
      ::_exit(127);
    }
    for (int i = 0; i < 400 && !fs::exists(dir + "/busy/.lock"); ++i) ::usleep(25000);
    ::usleep(200000);
    const std::string second = std::string(FESARM_BINARY) + " jagodnik2010 " + cfg + " --out " + dir +
                               "/busy > /dev/null 2> " + dir + "/busy_err.txt";
    CHECK(fesarm::test::exit_code(second) == 2);
    CHECK_THAT(fesarm::read_file(dir + "/busy_err.txt"), Catch::Contains("another fesarm process"));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  // A changed problem is refused for the same output directory.
  const std::string cmd = std::string(FESARM_BINARY) + " jagodnik2010 " + cfg + " --out " + dir +
                          "/straight --set muscle.constants.fl_width=0.6 > /dev/null 2> " + dir + "/err.txt";
  CHECK(fesarm::test::exit_code(cmd) == 2);
  CHECK_THAT(fesarm::read_file(dir + "/err.txt"), Catch::Contains("different problem") && Catch::Contains("fl_width"));
  fs::remove_all(dir);
}

TEST_CASE("the committed checkpoints resume to the committed runs and gains", "[jagodnik][resume][committed]") {
  // studies/results/jagodnik2010/{sa,cmaes}: every optimisation finished;
  // re-running the command on copies of problem.toml and checkpoints/ must
  // take each run as stored (the problem, checkpoint names, start points and
  // settings the study derives from the config are unchanged), for the
  // structures and the Discussion's extra runs alike. One evaluation task
  // keeps Table 4 short (it does not enter problem.toml).
  const std::string src = FESARM_SOURCE_DIR;
  for (const std::string which : {"sa", "cmaes"}) {
    const std::string committed = src + "/studies/results/jagodnik2010/" + which;
    const std::string out = make_tmp() + "/" + which;
    fs::create_directories(out);
    fs::copy(committed + "/checkpoints", out + "/checkpoints");
    fs::copy_file(committed + "/problem.toml", out + "/problem.toml");
    const std::string config = src + (which == "sa" ? "/configs/jagodnik2010_full.toml" : "/configs/jagodnik2010_cmaes.toml");
    INFO(which);
    REQUIRE(fesarm::test::exit_code(std::string(FESARM_BINARY) + " jagodnik2010 " + config + " --out " + out +
                                    " --set evaluation.tasks=1 --set figures.plot=false > " + out + ".log 2>&1") == 0);
    // optimisation_runs.csv without the session columns (evaluations made now, resumed, wall time).
    auto runs = [](const std::string& path) {
      std::istringstream in(fesarm::read_file(path));
      std::string out;
      for (std::string line; std::getline(in, line);) {
        std::vector<std::string> f;
        std::istringstream fields(line);
        for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
        REQUIRE(f.size() == 10);
        out += f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "," + f[4] + "," + f[7] + "," + f[9] + "\n";
      }
      return out;
    };
    CHECK(runs(out + "/optimisation_runs.csv") == runs(committed + "/optimisation_runs.csv"));
    CHECK(fesarm::read_file(out + "/gains.csv") == fesarm::read_file(committed + "/gains.csv"));
    CHECK(fesarm::read_file(out + "/seed_agreement.csv") == fesarm::read_file(committed + "/seed_agreement.csv"));
    // No optimisation ran again: every run and extra run was finished.
    CHECK_THAT(fesarm::read_file(out + "/optimisation_runs.csv"), !Catch::Contains(",false,"));
  }
}
