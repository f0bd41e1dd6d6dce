// The command-line front matter of every executable (studies/command_line.h,
// studies/output_directory.h): config paths that are not regular files, the
// previous run's results, the output-directory lock, exit codes, CLI11
// errors, and configs whose sampling or optimiser settings cannot work.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/atomic_file.h"
#include "engine/config_reader.h"
#include "engine/simulate.h"
#include "muscles/muscle_registry.h"
#include "studies/jagodnik2010/reach_config.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;

namespace {

struct Executable {
  std::string name;     // for messages
  std::string command;  // binary and subcommand
  bool has_out;         // takes --out DIR
  std::string result;   // the file that marks a finished run in DIR
};

std::vector<Executable> executables() {
  const std::string fesarm = FESARM_BINARY;
  return {{"fesarm simulate", fesarm + " simulate", true, "summary.json"},
          {"fesarm jagodnik2010", fesarm + " jagodnik2010", true, "report.md"},
          {"fesarm inspect", fesarm + " inspect", false, ""},
          {"fesarm study", fesarm + " study", true, "report.md"},
          {"fesarm_liao", FESARM_LIAO_BINARY, true, "summary.toml"},
          {"fesarm_freeman", FESARM_FREEMAN_BINARY, true, "summary.csv"}};
}

struct Run {
  int code;
  std::string err;
};

// `timeout` turns a blocked run into exit code 124 instead of a hung test.
Run run(const std::string& args, const std::string& dir) {
  const std::string err = dir + "/stderr.txt";
  const int code = fesarm::test::exit_code("timeout 60 " + args + " > /dev/null 2> " + err + " < /dev/null");
  return {code, fesarm::read_file(err)};
}

std::string with_out(const Executable& e, const std::string& config, const std::string& out) {
  return e.command + " " + config + (e.has_out ? " --out " + out : "");
}

}  // namespace

TEST_CASE("every executable refuses a config path that is a directory, a device or a FIFO, without blocking",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string fifo = dir + "/config.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  fs::create_directories(dir + "/config_dir.toml");
  const std::vector<std::pair<std::string, std::string>> paths = {
      {dir + "/config_dir.toml", "a directory"}, {"/dev/null", "a character device"}, {fifo, "a FIFO"}};
  for (const Executable& e : executables())
    for (const auto& [path, kind] : paths) {
      INFO(e.name << " on " << path);
      const auto t0 = std::chrono::steady_clock::now();
      const Run r = run(with_out(e, path, dir + "/out"), dir);
      CHECK(r.code == 2);
      CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
      CHECK_THAT(r.err, Catch::Contains("'" + path + "'") && Catch::Contains(kind) &&
                            Catch::Contains("not a regular file"));
      CHECK_FALSE(fs::exists(dir + "/out"));  // nothing made for a rejected config
    }
  fs::remove_all(dir);
}

TEST_CASE("a rejected config removes the previous run's result and leaves no lock, for every executable",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string bad = dir + "/typo.toml";
  fesarm::write_file_atomically(bad, "[no_such_section]\nkey = 1\n");
  for (const Executable& e : executables()) {
    if (!e.has_out) continue;
    INFO(e.name);
    const std::string out = dir + "/out_" + std::to_string(&e - &executables()[0]);
    fs::create_directories(out);
    fesarm::write_file_atomically(out + "/" + e.result, "from an earlier run\n");
    const Run r = run(with_out(e, bad, out), dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("typo.toml"));
    CHECK_FALSE(fs::exists(out + "/" + e.result));
    CHECK_FALSE(fs::exists(out + "/.lock"));
  }
  fs::remove_all(dir);
}

TEST_CASE("every executable that writes a folder refuses one that another process holds", "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string out = dir + "/busy";
  fs::create_directories(out);
  fesarm::write_file_atomically(dir + "/empty.toml", "");
  // The lock of a running fesarm process: an exclusive flock on DIR/.lock.
  const int fd = ::open((out + "/.lock").c_str(), O_CREAT | O_RDWR, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  for (const Executable& e : executables()) {
    if (!e.has_out) continue;
    INFO(e.name);
    const Run r = run(with_out(e, dir + "/empty.toml", out), dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("another fesarm process") && Catch::Contains(out));
  }
  ::close(fd);
  fs::remove_all(dir);
}

TEST_CASE("exit code 2 for command-line errors, unknown subcommands and unusable --out, in every executable",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string fesarm = FESARM_BINARY;
  const std::string cfg = std::string(FESARM_SOURCE_DIR) + "/configs/reach_example.toml";
  Run r = run(fesarm + " simulat " + cfg, dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown subcommand 'simulat'") && Catch::Contains("simulate, jagodnik2010, inspect") &&
                        Catch::Contains("did you mean 'simulate'?"));
  r = run(fesarm, dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("simulate, jagodnik2010, inspect"));
  CHECK(run(fesarm + " --help", dir).code == 0);
  CHECK(run(fesarm + " simulate --help", dir).code == 0);
  for (const Executable& e : executables()) {
    INFO(e.name);
    r = run(with_out(e, cfg, dir + "/never") + " --no-such-option", dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("--no-such-option"));
    if (!e.has_out) continue;
    // --out that is a file, or lies under one
    fesarm::write_file_atomically(dir + "/a_file", "x");
    for (const std::string& out : {dir + "/a_file", dir + "/a_file/sub"}) {
      r = run(with_out(e, cfg, out), dir);
      CHECK(r.code == 2);
      CHECK_THAT(r.err, Catch::Contains("--out '" + out + "'"));
    }
  }
  CHECK(run(std::string(FESARM_LIAO_BINARY) + " " + cfg, dir).code == 2);  // --out is required
  fs::remove_all(dir);
}

TEST_CASE("an output interval the run cannot sample is refused naming the key, before anything is written",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string fesarm = FESARM_BINARY;
  const std::string reach = std::string(FESARM_SOURCE_DIR) + "/configs/reach_example.toml";
  const std::string study = std::string(FESARM_SOURCE_DIR) + "/configs/jagodnik2010_quick.toml";
  const std::string scripted = std::string(FESARM_SOURCE_DIR) + "/configs/study_jagodnik2010_quick.toml";
  // 1e-300: lround(duration / interval) overflowed (0 samples, NaN metrics);
  // 1e-7: 2e7 samples, memory until std::bad_alloc; 1e-6: 2e6 samples.
  for (const char* interval : {"1e-300", "1e-7", "1e-6"}) {
    for (const std::string& cmd :
         {fesarm + " simulate " + reach, fesarm + " jagodnik2010 " + study, fesarm + " study " + scripted}) {
      INFO(cmd << " with " << interval);
      const Run r = run(cmd + " --out " + dir + "/out --set integrator.output_interval_s=" + interval, dir);
      CHECK(r.code == 2);
      CHECK_THAT(r.err, Catch::Contains("integrator.output_interval_s") && Catch::Contains("output samples"));
      CHECK_FALSE(fs::exists(dir + "/out"));
    }
  }
  // The longest movement at the default interval is accepted (600001 samples).
  fesarm::MuscleRegistry registry;
  fesarm::register_builtin_muscles(registry);
  const fesarm::ReachSetup longest =
      fesarm::read_reach_setup(fesarm::Config::from_file(reach, {"task.duration_s=600"}), registry);
  CHECK_NOTHROW(fesarm::validate(longest.simulation));
  fs::remove_all(dir);
}

TEST_CASE("optimiser settings the optimiser refuses are refused with their key before the folder is touched",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string cmd = std::string(FESARM_BINARY) + " jagodnik2010 " + FESARM_SOURCE_DIR +
                          "/configs/jagodnik2010_quick.toml --out " + dir + "/out ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set study.optimiser=sa --set sa.rt=1", "sa.rt"},
      {"--set cmaes.population_size=1", "cmaes.population_size"},
      {"--set cmaes.max_evaluations=3", "cmaes.max_evaluations"},
      {"--set figures.extra_run_evaluations=2", "figures.extra_run_evaluations"},
  };
  for (const auto& [sets, key] : cases) {
    INFO(sets);
    const Run r = run(cmd + sets, dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("'" + key + "'") && Catch::Contains("jagodnik2010_quick.toml"));
    CHECK_FALSE(fs::exists(dir + "/out"));  // no lock, problem.toml or checkpoints/
  }
  fs::remove_all(dir);
}

TEST_CASE("SIGTERM ends a long single simulation within seconds, exit 130, no summary", "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string out = dir + "/out";
  using Clock = std::chrono::steady_clock;
  // `ready` returns true once `wait_s` passed after `condition`; the signal
  // goes at `signalled`, and how long the process takes after it is measured.
  Clock::time_point signalled;
  auto ready_after = [&](std::function<bool()> condition, double wait_s) {
    auto since = std::make_shared<Clock::time_point>();
    return [&signalled, condition, wait_s, since]() {
      if (*since == Clock::time_point()) {
        if (!condition()) return false;
        *since = Clock::now();
      }
      if (Clock::now() - *since < std::chrono::duration<double>(wait_s)) return false;
      signalled = Clock::now();
      return true;
    };
  };
  // fesarm simulate: a 600-s movement at rtol 1e-11 (about 2.4 s of
  // integration since the issue-26 engine work; at rtol 1e-6 it integrates
  // in under 1 s and the signal came during the output writing), signalled
  // 0.3 s after the output folder is locked, inside the integration.
  int st = fesarm::test::run_until_then_signal(
      {FESARM_BINARY, "simulate", std::string(FESARM_SOURCE_DIR) + "/configs/reach_example.toml", "--out", out,
       "--set", "task.duration_s=600", "--set", "integrator.rtol=1e-11", "--set", "integrator.atol=1e-13",
       "--set", "integrator.output_interval_s=0.01"},
      ready_after([&] { return fs::exists(out + "/.lock"); }, 0.3), SIGTERM, 10000, 3000);
  double took = std::chrono::duration<double>(Clock::now() - signalled).count();
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  CHECK(took < 3.0);
  CHECK_FALSE(fs::exists(out + "/summary.json"));
  // The study: one trial of a 600-s movement, interrupted inside the first generation.
  const std::string cfg = dir + "/long.toml";
  fesarm::write_file_atomically(cfg, "[study]\nthreads = 1\n[task]\nduration_s = 600\n[cmaes]\nmax_evaluations = 12\n"
                                     "[evaluation]\ntasks = 1\n[figures]\nplot = false\n");
  st = fesarm::test::run_until_then_signal({FESARM_BINARY, "jagodnik2010", cfg, "--out", dir + "/study"},
                                           ready_after([&] { return fs::exists(dir + "/study/problem.toml"); }, 2.0),
                                           SIGTERM, 10000, 6000);
  took = std::chrono::duration<double>(Clock::now() - signalled).count();
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  CHECK(took < 3.0);
  CHECK(fs::exists(dir + "/study/checkpoints/2_cmaes_seed1.ckpt"));  // resumable from the start
  // fesarm_freeman: an ILC trial of a 180-s reference (about 12 s of integration).
  const std::string fcfg = dir + "/freeman_long.toml";
  fesarm::write_file_atomically(fcfg, "[reference]\nwait_s = 60\nmove_s = 120\n[ilc]\ntrials = 2\n"
                                      "design_ratios = [0.07]\n");
  st = fesarm::test::run_until_then_signal({FESARM_FREEMAN_BINARY, fcfg, "--out", dir + "/freeman"},
                                           ready_after([&] { return fs::exists(dir + "/freeman/linearisation.csv"); },
                                                       2.0),
                                           SIGTERM, 10000, 6000);
  took = std::chrono::duration<double>(Clock::now() - signalled).count();
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  CHECK(took < 3.0);
  CHECK_FALSE(fs::exists(dir + "/freeman/summary.csv"));
  fs::remove_all(dir);
}

TEST_CASE("fesarm_liao: a model path that is no regular file and unbounded grids are refused naming the key",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  const std::string cmd = std::string(FESARM_LIAO_BINARY) + " " + FESARM_SOURCE_DIR + "/configs/liao_push.toml --out " +
                          dir + "/out ";
  std::string many = "[";
  for (int i = 0; i < 400; ++i) many += (i ? "," : "") + std::to_string(-0.2 + 0.001 * i);
  many += "]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set arm.osim_path=/dev/null", "arm.osim_path"},
      {"--set arm.osim_path=" + dir, "arm.osim_path"},
      {"--set output.scan_step_deg=1e-300", "output.scan_step_deg"},  // q2 += step never advanced
      {"--set map.enabled=true --set map.lateral_m=" + many + " --set map.anterior_m=" + many, "map.lateral_m"},
  };
  for (const auto& [sets, key] : cases) {
    INFO(sets.substr(0, 80));
    const Run r = run(cmd + sets, dir);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("'" + key + "'"));
    CHECK_FALSE(fs::exists(dir + "/out"));
  }
  fs::remove_all(dir);
}

TEST_CASE("exit code 3 when a solver fails: the integrator in fesarm simulate, Ipopt in fesarm_liao",
          "[reliability][cli]") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_front");
  Run r = run(std::string(FESARM_BINARY) + " simulate " + FESARM_SOURCE_DIR + "/configs/reach_example.toml --out " +
                  dir + "/sim --set integrator.max_steps=3",
              dir);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Catch::Contains("integration failed") && Catch::Contains("CV_TOO_MUCH_WORK"));
  r = run(std::string(FESARM_LIAO_BINARY) + " " + FESARM_SOURCE_DIR + "/configs/liao_push.toml --out " + dir +
              "/liao --set ipopt.max_iter=1 --set output.plots=false --set output.timing_repeats=0 "
              "--set output.scan_step_deg=0",
          dir);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Catch::Contains("Maximum_Iterations_Exceeded"));
  fs::remove_all(dir);
}
