// fesarm_freeman under mpirun (issue 27): its independent ILC runs (design
// models, ellipse widths) spread over ranks x threads give the files of one
// process, bit for bit; a job killed as a whole resumes on another number
// of ranks and ends identical; a rank that dies stops the job (mpirun's
// message, no hang) and the job then resumes. The trial message keeps
// every bit. Skipped (with a warning) in a build without MPI.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "engine/atomic_file.h"
#include "studies/freeman_ilc/freeman_trial_message.h"
#include "studies/freeman_ilc/ilc_run.h"
#include "tests/mpi/mpi_test_support.h"
#include "tests/freeman/checkpointed_trials.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;
using namespace fesarm::test;

namespace {

// Short trials (0.5 s wait + 1.5 s movement at 20 ms): 2 design models x 3
// trials + 2 ellipse widths x 2 trials, about 0.3 s of CPU in all.
const char* kStudy = R"(
[reference]
wait_s = 0.5
move_s = 1.5
[ilc]
trials = 3
sample_time_s = 0.02
design_ratios = [0.07, 0.4]
[sensitivity]
ellipse_semi_minor_m = [0.03, 0.05]
ellipse_trials = 2
[integrator]
relative_tolerance = 1e-6
absolute_tolerance = 1e-8
)";

std::string freeman(const std::string& dir, const std::string& out, int ranks, int threads,
                    const std::string& extra = "") {
  return (ranks > 1 ? mpirun(ranks) : std::string()) + FESARM_FREEMAN_BINARY + " " + dir + "/study.toml --out " +
         out + " --threads " + std::to_string(threads) + extra;
}

int run(const std::string& dir, const std::string& out, int ranks, int threads, const std::string& extra = "") {
  return exit_code(freeman(dir, out, ranks, threads, extra) + " > " + out + ".log 2>&1");
}

// Every file under a (relative path -> contents), the lock aside.
std::vector<std::pair<std::string, std::string>> files_under(const std::string& a) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file() && e.path().filename().string().find(".lock") == std::string::npos &&
        e.path().filename().string().find(".tmp.") == std::string::npos)  // a killed writer's leftover
      files.emplace_back(fs::relative(e.path(), a).string(), fesarm::read_file(e.path().string()));
  std::sort(files.begin(), files.end());
  return files;
}

void require_same_files(const std::string& a, const std::string& b) {
  const auto fa = files_under(a), fb = files_under(b);
  REQUIRE(fa.size() > 10);
  REQUIRE(fa.size() == fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    INFO(b << "/" << fb[i].first);
    CHECK(fa[i].first == fb[i].first);
    CHECK(fa[i].second == fb[i].second);
  }
}

bool wait_for_trials(const std::string& ck, int trials, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (checkpointed_trials(ck) < trials) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    ::usleep(10000);
  }
  return true;
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

}  // namespace

TEST_CASE("freeman trial messages round-trip exactly, with and without the samples", "[mpi][message][freeman]") {
  const int N = 7;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  fesarm::TrialResult r;
  r.rms_hand_error_mm = g(rng);
  r.rms_thf_error_deg = g(rng);
  r.e_rad = Eigen::VectorXd::NullaryExpr(N, [&] { return g(rng); });
  for (Eigen::VectorXd* v : {&r.t_s, &r.thu, &r.thf, &r.v, &r.excitation, &r.T_beta_Nm, &r.w_Nm, &r.hand_error_mm})
    *v = Eigen::VectorXd::NullaryExpr(N + 1, [&] { return g(rng); });
  const fesarm::TrialResult b = fesarm::decode_trial_result(fesarm::encode(r, true), N);
  CHECK(std::memcmp(&b.rms_hand_error_mm, &r.rms_hand_error_mm, sizeof(double)) == 0);
  CHECK(std::memcmp(&b.rms_thf_error_deg, &r.rms_thf_error_deg, sizeof(double)) == 0);
  CHECK(same_bits(b.e_rad, r.e_rad));
  CHECK(same_bits(b.t_s, r.t_s));
  CHECK(same_bits(b.thf, r.thf));
  CHECK(same_bits(b.hand_error_mm, r.hand_error_mm));
  const fesarm::TrialResult c = fesarm::decode_trial_result(fesarm::encode(r, false), N);
  CHECK(same_bits(c.e_rad, r.e_rad));
  CHECK(c.t_s.size() == 0);
  std::vector<double> cut = fesarm::encode(r, true);
  cut.pop_back();
  CHECK_THROWS_WITH(fesarm::decode_trial_result(cut, N), Catch::Contains("expected"));
  CHECK_THROWS(fesarm::decode_trial_result(fesarm::encode(r, false), N + 1));
}

TEST_CASE("MPI: fesarm_freeman on 1-3 ranks with 1 or 2 threads writes the files of one process", "[mpi][freeman]") {
  const std::string dir = make_temp_dir("fesarm_mpi_freeman");
  std::ofstream(dir + "/study.toml") << kStudy;
  REQUIRE(run(dir, dir + "/reference", 1, 1) == 0);
  REQUIRE(run(dir, dir + "/t2", 1, 2) == 0);
  require_same_files(dir + "/reference", dir + "/t2");
  if (!have_mpi()) return;
  REQUIRE(run(dir, dir + "/r2t1", 2, 1) == 0);
  require_same_files(dir + "/reference", dir + "/r2t1");
  REQUIRE(run(dir, dir + "/r3t2", 3, 2) == 0);
  require_same_files(dir + "/reference", dir + "/r3t2");
  // only rank 0 prints (and writes)
  const std::string log = fesarm::read_file(dir + "/r3t2.log");
  CHECK(log.find("design r0.4") == log.rfind("design r0.4"));
  fs::remove_all(dir);
}

TEST_CASE("MPI: fesarm_freeman killed as a whole, or losing a rank, resumes on another number of ranks identical",
          "[mpi][freeman][slow]") {
  if (!have_mpi()) return;
  const std::string dir = make_temp_dir("fesarm_mpi_freeman");
  std::ofstream(dir + "/study.toml") << kStudy;
  // a run long enough to be caught in the middle (a trial of this config takes a few ms since the issue-26 trial path)
  const std::string longer = " --set ilc.trials=200";
  REQUIRE(run(dir, dir + "/reference", 1, 2, longer) == 0);
  const std::string ck = "/model_r0.4/checkpoint.txt";
  {  // kill -9 of mpirun and every rank at once (a node lost)
    const std::string out = dir + "/killed";
    const pid_t job = start(freeman(dir, out, 3, 1, longer) + " > " + out + ".log1 2>&1");
    REQUIRE(wait_for_trials(out + ck, 3, 60.0));
    kill_job_and_ranks(job, 3);
    CHECK(checkpointed_trials(out + ck) < 200);
    CHECK_FALSE(fs::exists(out + "/summary.csv"));
    REQUIRE(run(dir, out, 2, 2, longer) == 0);
    require_same_files(dir + "/reference", out);
  }
  {  // rank 2 dies: mpirun stops the job with its message, no hang
    const std::string out = dir + "/dead";
    const pid_t job = start(freeman(dir, out, 3, 1, longer) + " > " + out + ".log1 2>&1");
    REQUIRE(wait_for_trials(out + ck, 3, 60.0));
    kill_rank_and_check_job_stops(job, 2, out + ".log1");
    CHECK_FALSE(fs::exists(out + "/summary.csv"));
    REQUIRE(run(dir, out, 1, 1, longer) == 0);
    require_same_files(dir + "/reference", out);
  }
  fs::remove_all(dir);
}

TEST_CASE("job arrays: fesarm_freeman --shard I/N parts merged with --merge give the files of a single run",
          "[mpi][shard][freeman]") {
  const std::string dir = make_temp_dir("fesarm_freeman_shard");
  std::ofstream(dir + "/study.toml") << kStudy;
  REQUIRE(run(dir, dir + "/single", 1, 1) == 0);
  // 4 runs in 3 shards (one of them on 2 ranks, if MPI is there)
  REQUIRE(run(dir, dir + "/s0", 1, 2, " --shard 0/3") == 0);
  CHECK_FALSE(fs::exists(dir + "/s0/summary.csv"));  // a shard runs its ILC runs only
  CHECK(fs::exists(dir + "/s0/model_r0.07/checkpoint.txt"));
  CHECK_FALSE(fs::exists(dir + "/s0/model_r0.4"));
  REQUIRE(run(dir, dir + "/s1", have_mpi() ? 2 : 1, 1, " --shard 1/3") == 0);
  REQUIRE(run(dir, dir + "/s2", 1, 1, " --shard 2/3") == 0);
  const std::string shards = " --merge " + dir + "/s0 " + dir + "/s1 " + dir + "/s2";
  REQUIRE(run(dir, dir + "/merged", 1, 1, shards) == 0);
  require_same_files(dir + "/single", dir + "/merged");
  // refused (exit 2, naming the problem): a shard missing, another config, a bad --shard
  CHECK(run(dir, dir + "/x", 1, 1, " --merge " + dir + "/s0 " + dir + "/s1") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/x.log"), Catch::Contains("ellipse_w0.03 is in none of the shards"));
  CHECK(run(dir, dir + "/y", 1, 1, shards + " --set ilc.trials=4") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/y.log"), Catch::Contains("different problem"));
  // a shard with no run (6 shards of 4 runs) runs none and is finished
  REQUIRE(run(dir, dir + "/empty", 1, 1, " --shard 5/6") == 0);
  CHECK(fs::exists(dir + "/empty/shard_done.txt"));
  CHECK_FALSE(fs::exists(dir + "/empty/model_r0.07"));
  CHECK(run(dir, dir + "/z", 1, 1, " --shard 3/3") == 2);
  CHECK_THAT(fesarm::read_file(dir + "/z.log"), Catch::Contains("--shard '3/3'"));
  fs::remove_all(dir);
}
