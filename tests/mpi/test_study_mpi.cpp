// fesarm jagodnik2010 under mpirun (issue 27): the same outputs, bit for bit,
// on 1, 2 and 3 ranks with 1 or 2 threads each (SA with speculation, and the
// P-only CMA-ES run); a job killed as a whole resumes with another number of
// ranks and ends identical; a rank that dies stops the job (mpirun's abort,
// never a hang) and the job then resumes. Skipped, with a message, in a
// build without MPI. Oversubscribed: this machine has 2 cores.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "engine/atomic_file.h"
#include "optimisation/process_group.h"
#include "tests/mpi/mpi_test_support.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;

namespace {

using fesarm::test::have_mpi;
using fesarm::test::kill_job_and_ranks;
using fesarm::test::kill_rank_and_check_job_stops;
using fesarm::test::mpirun;
using fesarm::test::rank_pid;
using fesarm::test::start;
using fesarm::test::wait_for_file;
using fesarm::test::wait_with_timeout;

// Short movements, a few SA temperatures, a 2-generation CMA-ES, 2 tasks of
// Table 4's robustness test (one arm per task): about 0.3 s of CPU.
const char* kStudy = R"(
[study]
controllers = ["2"]
optimiser = "sa"
seeds = [3]
threads = 1
[task]
duration_s = 0.1
[sa]
ns = 1
nt = 2
rt = 0.2
initial_temperature = 5.0
min_temperature = 0.05
checkpoint_every_s = 0
[evaluation]
tasks = 2
tests = ["robustness"]
[figures]
p_only_comparison = true
pid_comparison = false
low_weight_per_N = 0
extra_run_evaluations = 8
plot = false
)";

const char* const kOutputs[] = {"table3.csv", "table4.csv", "table4_trials.csv", "gains.csv", "seed_agreement.csv",
                                "p_only_timeseries.csv", "fig4_timeseries.csv"};

struct Run {
  int ranks = 1, threads = 1, speculation = 1;
  std::string extra = "";  // more --set options
};

// The kill tests need a run long enough to be caught in the middle.
const char* const kLonger = " --set sa.rt=0.5";

std::string command(const std::string& dir, const std::string& out, const Run& r) {
  return (r.ranks > 1 ? mpirun(r.ranks) : std::string()) + FESARM_BINARY + " jagodnik2010 " + dir +
         "/study.toml --out " + out + " --set study.threads=" + std::to_string(r.threads) +
         " --set sa.speculation=" + std::to_string(r.speculation) + r.extra;
}

int run(const std::string& dir, const std::string& out, const Run& r) {
  return fesarm::test::exit_code(command(dir, out, r) + " > " + out + ".log 2>&1");
}

std::string setup(const std::string& extra = "") {
  const std::string dir = fesarm::test::make_temp_dir("fesarm_mpi");
  std::ofstream(dir + "/study.toml") << kStudy;
  REQUIRE(run(dir, dir + "/reference", Run{1, 1, 1, extra}) == 0);
  return dir;
}

void require_same_outputs(const std::string& a, const std::string& b) {
  for (const char* f : kOutputs) {
    INFO(b << "/" << f);
    REQUIRE(fs::exists(b + "/" + f));
    CHECK(fesarm::read_file(a + "/" + f) == fesarm::read_file(b + "/" + f));
  }
}

}  // namespace

TEST_CASE("MPI: one process on 1 and 2 threads, speculation 1 and 4, gives the same outputs", "[mpi]") {
  const std::string dir = setup();
  REQUIRE(run(dir, dir + "/t2", Run{1, 2, 4}) == 0);
  require_same_outputs(dir + "/reference", dir + "/t2");
  fs::remove_all(dir);
}

TEST_CASE("MPI: 2 ranks with 1 and 2 threads give the outputs of one process", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = setup();
  REQUIRE(run(dir, dir + "/r2t1", Run{2, 1, 2}) == 0);
  require_same_outputs(dir + "/reference", dir + "/r2t1");
  REQUIRE(run(dir, dir + "/r2t2", Run{2, 2, 0}) == 0);
  require_same_outputs(dir + "/reference", dir + "/r2t2");
  fs::remove_all(dir);
}

TEST_CASE("MPI: 3 ranks with 1 and 2 threads give the outputs of one process", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = setup();
  // Both speculation modes (tree is the default): the same outputs.
  REQUIRE(run(dir, dir + "/r3t1", Run{3, 1, 5, " --set sa.speculation_mode=linear"}) == 0);
  require_same_outputs(dir + "/reference", dir + "/r3t1");
  REQUIRE(run(dir, dir + "/r3t2", Run{3, 2, 3}) == 0);
  require_same_outputs(dir + "/reference", dir + "/r3t2");
  // Only rank 0 writes: one log line per optimisation, not one per rank.
  const std::string log = fesarm::read_file(dir + "/r3t2.log");
  CHECK(log.find("== optimising controller 2") == log.rfind("== optimising controller 2"));
  fs::remove_all(dir);
}

TEST_CASE("MPI: a job killed as a whole resumes on another number of ranks and ends identical", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = setup(kLonger);
  const std::string out = dir + "/killed";
  // kill -9 of mpirun and every rank at once (a node lost), inside the SA run.
  const pid_t job = start(command(dir, out, Run{3, 1, 2, kLonger}) + " > " + out + ".log1 2>&1");
  REQUIRE(wait_for_file(out + "/checkpoints/2_sa_seed3.ckpt", 60.0));
  ::usleep(100000);
  kill_job_and_ranks(job, 3);
  CHECK_FALSE(fs::exists(out + "/report.md"));
  REQUIRE(run(dir, out, Run{2, 2, 3, kLonger}) == 0);
  require_same_outputs(dir + "/reference", out);
  fs::remove_all(dir);
}

TEST_CASE("MPI: a rank that dies stops the job with mpirun's message, never a hang; the job then resumes", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = setup(kLonger);
  const std::string out = dir + "/dead";
  const pid_t job = start(command(dir, out, Run{3, 1, 2, kLonger}) + " > " + out + ".log1 2>&1");
  REQUIRE(wait_for_file(out + "/checkpoints/2_sa_seed3.ckpt", 60.0));
  kill_rank_and_check_job_stops(job, 2, out + ".log1");
  REQUIRE(run(dir, out, Run{1, 1, 1, kLonger}) == 0);
  require_same_outputs(dir + "/reference", out);
  fs::remove_all(dir);
}

TEST_CASE("MPI: a rank that hangs is given up after FESARM_MPI_TIMEOUT_S, named, and the job aborted", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = fesarm::test::make_temp_dir("fesarm_mpi");
  std::ofstream(dir + "/study.toml") << kStudy;
  const std::string out = dir + "/hung";
  const pid_t job = start("env FESARM_MPI_TIMEOUT_S=2 " + command(dir, out, Run{3, 1, 2, kLonger}) + " > " + out +
                          ".log 2>&1");
  REQUIRE(wait_for_file(out + "/checkpoints/2_sa_seed3.ckpt", 60.0));
  pid_t worker = 0;
  for (int i = 0; i < 100 && !(worker = rank_pid(job, 2)); ++i) ::usleep(20000);
  REQUIRE(worker > 0);
  ::kill(worker, SIGSTOP);  // alive but silent
  const int status = wait_with_timeout(job, 60.0);
  ::kill(worker, SIGKILL);
  REQUIRE(status != -1);  // no hang
  CHECK_FALSE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  const std::string log = fesarm::read_file(out + ".log");
  INFO(log);
  // Stopped while computing, rank 0 waits for its result; stopped between
  // trials, for it to take the next one: either way it names rank 2.
  CHECK_THAT(log, (Catch::Contains("rank 2 sent no result for 2 s") || Catch::Contains("rank 2 took no work for 2 s")) &&
                      Catch::Contains("Re-run the same command"));
  fs::remove_all(dir);
}

TEST_CASE("MPI: a malformed FESARM_MPI_TIMEOUT_S is bad input (exit 2) naming the variable", "[mpi]") {
  if (!have_mpi()) return;
  const std::string dir = fesarm::test::make_temp_dir("fesarm_mpi");
  std::ofstream(dir + "/study.toml") << kStudy;
  const std::string cmd = "FESARM_MPI_TIMEOUT_S=soon " + command(dir, dir + "/o", Run{2, 1, 1}) + " > " + dir +
                          "/err.txt 2>&1";
  CHECK(fesarm::test::exit_code(cmd) == 2);
  CHECK_THAT(fesarm::read_file(dir + "/err.txt"), Catch::Contains("FESARM_MPI_TIMEOUT_S = 'soon'"));
  fs::remove_all(dir);
}

TEST_CASE("job arrays: --shard I/N parts merged with --merge give the tables of a single run", "[mpi][shard]") {
  // No MPI needed: each shard is an ordinary run (which may itself be an MPI job).
  const std::string dir = fesarm::test::make_temp_dir("fesarm_shard");
  std::ofstream(dir + "/study.toml") << R"(
[study]
controllers = ["2", "16"]
optimiser = "cmaes"
seeds = [1]
threads = 2
[task]
duration_s = 0.1
[cmaes]
max_evaluations = 12
[evaluation]
tasks = 2
tests = ["robustness"]
[figures]
p_only_comparison = false
pid_comparison = false
low_weight_per_N = 0
plot = false
)";
  const std::string fesarm_cmd = std::string(FESARM_BINARY) + " jagodnik2010 " + dir + "/study.toml --out ";
  auto run_cmd = [&](const std::string& args, const std::string& log) {
    return fesarm::test::exit_code(fesarm_cmd + args + " > " + dir + "/" + log + " 2>&1");
  };
  REQUIRE(run_cmd(dir + "/single", "single.log") == 0);
  // A merge before the shards are done is refused.
  REQUIRE(run_cmd(dir + "/part0 --shard 0/2", "p0.log") == 0);
  CHECK_FALSE(fs::exists(dir + "/part0/table3.csv"));  // a shard only optimises
  fs::create_directories(dir + "/part1/checkpoints");  // as a shard killed before its end leaves it
  fs::copy_file(dir + "/part0/problem.toml", dir + "/part1/problem.toml");
  CHECK(run_cmd(dir + "/early --merge " + dir + "/part0 " + dir + "/part1", "early.log") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/early.log"), Catch::Contains("has not finished"));
  fs::remove_all(dir + "/part1");
  REQUIRE(run_cmd(dir + "/part1 --shard 1/2", "p1.log") == 0);
  REQUIRE(run_cmd(dir + "/merged --merge " + dir + "/part0 " + dir + "/part1", "merged.log") == 0);
  for (const char* f : {"table3.csv", "table4.csv", "table4_trials.csv", "gains.csv", "seed_agreement.csv",
                        "fig4_timeseries.csv"}) {
    INFO(f);
    CHECK(fesarm::read_file(dir + "/single/" + f) == fesarm::read_file(dir + std::string("/merged/") + f));
  }
  // Bad input: exit 2 with the option named.
  CHECK(run_cmd(dir + "/x --shard 2/2", "bad1.log") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/bad1.log"), Catch::Contains("--shard '2/2'"));
  CHECK(run_cmd(dir + "/y --shard 0/2 --set study.warm_start=true", "bad2.log") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/bad2.log"), Catch::Contains("warm_start"));
  CHECK(run_cmd(dir + "/z --merge " + dir + "/part0 --set study.effort_weight_per_N=0.1", "bad3.log") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/bad3.log"), Catch::Contains("different problem"));
  fs::remove_all(dir);
}

#ifdef FESARM_LIAO_BINARY
TEST_CASE("MPI: fesarm_liao's stability map is the same on one process and on 2 ranks", "[mpi][slow]") {
  if (!have_mpi()) return;
  const std::string dir = fesarm::test::make_temp_dir("fesarm_mpi_liao");
  const std::string sets =
      " --set output.plots=false --set output.timing_repeats=0 --set output.scan_step_deg=0"
      " --set proposed.uniform_starts=0 --set map.enabled=true --set map.anterior_m=[0.22,0.27]"
      " --set map.vertical_m=[-0.05] --set map.force_N=[30.0] --set map.threads=1";
  const std::string args = std::string(" ") + FESARM_SOURCE_DIR + "/configs/liao_push.toml" + sets;
  REQUIRE(fesarm::test::exit_code(std::string(FESARM_LIAO_BINARY) + args + " --out " + dir + "/one > " + dir +
                                  "/one.log 2>&1") == 0);
  REQUIRE(fesarm::test::exit_code(mpirun(2) + FESARM_LIAO_BINARY + args + " --out " + dir + "/two > " + dir +
                                  "/two.log 2>&1") == 0);
  const std::string map = fesarm::read_file(dir + "/one/map.csv");
  CHECK(std::count(map.begin(), map.end(), '\n') == 3);  // header + 2 points
  CHECK(map == fesarm::read_file(dir + "/two/map.csv"));
  CHECK(fesarm::read_file(dir + "/one/eigen.csv") == fesarm::read_file(dir + "/two/eigen.csv"));
  fs::remove_all(dir);
}
#endif

TEST_CASE("MPI: fesarm study on 2 ranks gives the outputs of one process", "[mpi][study]") {
  if (!have_mpi()) return;
  // The generic study's movements are the same jobs (studies/study/study_jobs.h).
  const std::string dir = fesarm::test::make_temp_dir("fesarm_mpi_study");
  std::ofstream(dir + "/study.toml") << R"(
[arm]
model = "jagodnik2010"
[task]
duration_s = 0.1
[controllers.pd]
layout = "jagodnik2010_2"
start = [1.0, 0.2]
[optimiser]
method = "cmaes"
threads = 1
[cmaes]
max_evaluations = 12
[test_tasks]
kind = "random"
count = 3
[tests.weak]
strength_random = [0.5, 1.0]
[study]
plot = false
)";
  const std::string one = std::string(FESARM_BINARY) + " study " + dir + "/study.toml --out ";
  REQUIRE(fesarm::test::exit_code(one + dir + "/one > " + dir + "/one.log 2>&1") == 0);
  REQUIRE(fesarm::test::exit_code(mpirun(2) + one + dir + "/two > " + dir + "/two.log 2>&1") == 0);
  for (const char* f : {"training.csv", "tests.csv", "results_exact.csv", "gains.csv", "movement_pd.csv"}) {
    INFO(f);
    CHECK(fesarm::read_file(dir + "/one/" + f) == fesarm::read_file(dir + "/two/" + f));
  }
  CHECK_THAT(fesarm::read_file(dir + "/two.log"), Catch::Contains("movements spread over 2 workers"));
  fs::remove_all(dir);
}
