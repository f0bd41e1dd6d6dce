// The fesarm_freeman command survives SIGTERM, SIGINT and kill -9 after a
// trial has been checkpointed: rerunning the same command resumes and ends
// with the same files, bit for bit, as an uninterrupted run.
#include <catch2/catch.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/atomic_file.h"
#include "tests/freeman/checkpointed_trials.h"
#include "tests/support/cli_process.h"
#include "studies/freeman_ilc/ilc_run.h"

namespace fs = std::filesystem;

namespace {

using fesarm::test::checkpointed_trials;

// Short trials (0.5 s wait + 1.5 s movement at 20 ms), one design model.
const char* kStudy = R"(
[reference]
wait_s = 0.5
move_s = 1.5
[ilc]
trials = 8
sample_time_s = 0.02
design_ratios = [0.07]
[sensitivity]
ellipse_semi_minor_m = [0.03, 0.05]
ellipse_trials = 2
[integrator]
relative_tolerance = 1e-6
absolute_tolerance = 1e-8
)";

std::string make_tmp() { return fesarm::test::make_temp_dir("fesarm_freeman_resume"); }

int run_to_end(const std::string& cfg, const std::string& out) {
  return fesarm::test::exit_code(std::string(FREEMAN_BINARY) + " " + cfg + " --out " + out + " > /dev/null 2>&1");
}

// Start the command, wait until `trials` trials are checkpointed, send `sig`,
// reap it; returns the wait status.
int run_and_kill(const std::string& cfg, const std::string& out, int sig, int trials) {
  const std::string ck = out + "/model_r0.07/checkpoint.txt";
  return fesarm::test::run_until_then_signal({FREEMAN_BINARY, cfg, "--out", out},
                                             [&] { return checkpointed_trials(ck) >= trials; }, sig, 5000, 6000);
}

std::vector<std::string> result_files(const std::string& out) {
  std::vector<std::string> names = {"summary.csv", "effective_config.toml", "design.csv", "linearisation.csv",
                                    "model_r0.07/norms.csv", "model_r0.07/checkpoint.txt",
                                    "ellipse_sensitivity.csv", "ellipse_w0.03/checkpoint.txt",
                                    "ellipse_w0.05/norms.csv", "report.md"};
  for (int k = 1; k <= 8; ++k) {
    char b[40];
    std::snprintf(b, sizeof b, "model_r0.07/trial_%02d.csv", k);
    names.push_back(b);
  }
  return names;
}

}  // namespace

TEST_CASE("freeman CLI resumes after SIGTERM, SIGINT and kill -9 with bit-identical results",
          "[freeman][resume][cli]") {
  const std::string dir = make_tmp();
  const std::string cfg = dir + "/study.toml";
  std::ofstream(cfg) << kStudy;
  REQUIRE(run_to_end(cfg, dir + "/straight") == 0);
  int k = 0;
  for (int sig : {SIGTERM, SIGINT, SIGKILL}) {
    INFO("signal " << sig);
    const std::string out = dir + "/killed" + std::to_string(k++);
    const int st = run_and_kill(cfg, out, sig, 2);
    if (sig == SIGKILL) {
      CHECK(WIFSIGNALED(st));
    } else {  // finishes the running trial, checkpoints, exits 130
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 130);
    }
    const int done = checkpointed_trials(out + "/model_r0.07/checkpoint.txt");
    CHECK(done >= 2);
    CHECK(done < 8);                              // it was stopped before the end...
    CHECK_FALSE(fs::exists(out + "/summary.csv"));  // ...and wrote no summary
    REQUIRE(run_to_end(cfg, out) == 0);           // the same command resumes
    for (const std::string& f : result_files(dir + "/straight")) {
      INFO(f);
      REQUIRE(fs::exists(out + "/" + f));
      CHECK(fesarm::read_file(out + "/" + f) == fesarm::read_file(dir + "/straight/" + f));
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("freeman CLI exit codes: 2 for a config error naming the key, 3 for an integrator failure",
          "[freeman][config]") {
  const std::string dir = make_tmp();
  // Runs the binary on kStudy edited by `edit`; returns the exit code, stderr in err.
  auto run = [&](const std::string& name, const std::string& study, std::string& err) {
    const std::string cfg = dir + "/" + name + ".toml", log = dir + "/" + name + ".err";
    fesarm::write_file_atomically(cfg, study);
    const std::string cmd = std::string(FREEMAN_BINARY) + " " + cfg + " --out " + dir + "/" + name +
                            " > /dev/null 2> " + log;
    const int code = fesarm::test::exit_code(cmd);
    err = fesarm::read_file(log);
    return code;
  };
  std::string err;
  CHECK(run("typo", std::string(kStudy) + "[triceps]\nthreshhold_us = 40.0\n", err) == 2);
  CHECK_THAT(err, Catch::Contains("threshhold_us"));
  CHECK_THAT(err, Catch::Contains("typo.toml"));
  // A maximum step of 1e-9 s exhausts the integrator's step budget in the
  // first sample (the default, ARKODE's explicit Runge-Kutta: "ERK").
  std::string steps = kStudy;
  steps.replace(steps.find("[integrator]"), 12, "[integrator]\nmax_step_s = 1e-9");
  CHECK(run("steps", steps, err) == 3);
  CHECK_THAT(err, Catch::Contains("ERK"));
  fs::remove_all(dir);
}
