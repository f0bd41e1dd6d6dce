// Job arrays for Liao's stability map (issue 27): `fesarm_liao --shard I/N`
// parts merged with `--merge` give the map of a single run, every double
// exactly; a merge of unfinished, missing, doubled or foreign shards is
// refused naming the folder.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "engine/atomic_file.h"
#include "engine/bad_input.h"
#include "studies/liao/liao_map_shard.h"
#include "tests/mpi/mpi_test_support.h"
#include "tests/support/cli_process.h"

namespace fs = std::filesystem;
using namespace fesarm;

namespace {

// Awkward doubles for the file's round trip: no decimal representation
// shorter than 17 digits, subnormal, signed zero, nan, inf.
JobOutput fake_point(const JobInput& in) {
  return {in[0] * M_PI, in[1] / 3.0, in[3] * 1e-310, -0.0, std::numeric_limits<double>::quiet_NaN(),
          -std::numeric_limits<double>::infinity(), std::nextafter(in[2], 1.0)};
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

}  // namespace

TEST_CASE("liao map shards: merged, every point is the single run's, bit for bit", "[mpi][shard][liao]") {
  const std::string dir = test::make_temp_dir("fesarm_liao_shard");
  LiaoStudyConfig cfg;
  cfg.map.enabled = true;
  cfg.map.lateral_m = {0.11, 0.13};
  cfg.map.anterior_m = {0.22, 0.27, 0.3};
  cfg.map.vertical_m = {-0.05};
  cfg.map.force_N = {10.0, 30.0};
  const std::string problem = "the problem\n";
  const std::vector<JobInput> inputs = liao_map_inputs(cfg);
  REQUIRE(inputs.size() == 12);
  const auto threads = make_thread_evaluator(fake_point, 2);
  const std::vector<JobOutput> single = threads->map(inputs);
  for (int i = 0; i < 3; ++i) {
    fs::create_directories(dir + "/s" + std::to_string(i));
    CHECK(run_liao_map_shard(cfg, ShardOption{i, 3}, *threads, dir + "/s" + std::to_string(i), problem) == 4);
  }
  const auto merged = merged_liao_map(cfg, {dir + "/s0", dir + "/s1", dir + "/s2"}, problem);
  const std::vector<JobOutput> back = merged->map(inputs);
  REQUIRE(back.size() == single.size());
  for (std::size_t i = 0; i < single.size(); ++i) {
    INFO("point " << i);
    CHECK(same_bits(back[i], single[i]));
  }
  // refused: a shard missing, given twice, of another problem, not finished
  CHECK_THROWS_WITH(merged_liao_map(cfg, {dir + "/s0", dir + "/s2"}, problem), Catch::Contains("in none of the shards"));
  CHECK_THROWS_WITH(merged_liao_map(cfg, {dir + "/s0", dir + "/s1", dir + "/s2", dir + "/s1"}, problem),
                    Catch::Contains("also in"));
  CHECK_THROWS_WITH(merged_liao_map(cfg, {dir + "/s0", dir + "/s1", dir + "/s2"}, "another\n"),
                    Catch::Contains("different problem"));
  fs::remove(dir + "/s1/shard_done.txt");
  CHECK_THROWS_WITH(merged_liao_map(cfg, {dir + "/s0", dir + "/s1", dir + "/s2"}, problem),
                    Catch::Contains("has not finished"));
  LiaoStudyConfig other = cfg;
  other.map.force_N = {10.0, 31.0};  // same size, other points
  CHECK_THROWS_WITH(merged_liao_map(other, {dir + "/s0", dir + "/s2"}, problem), Catch::Contains("in none"));
  CHECK_THROWS_AS(parse_shard_option("3/3"), BadInput);
  CHECK_THROWS_WITH(parse_shard_option("1-3"), Catch::Contains("--shard '1-3'"));
  CHECK(parse_shard_option("2/5").takes(7));
  fs::remove_all(dir);
}

#ifdef FESARM_LIAO_BINARY
TEST_CASE("liao map shards: fesarm_liao --shard parts (one on 2 ranks) merged give the single run's map",
          "[mpi][shard][liao][slow]") {
  const std::string dir = test::make_temp_dir("fesarm_liao_shard");
  const std::string args = std::string(" ") + FESARM_SOURCE_DIR +
                           "/configs/liao_push.toml --set output.plots=false --set output.timing_repeats=0"
                           " --set output.scan_step_deg=0 --set proposed.uniform_starts=0 --set map.enabled=true"
                           " --set map.lateral_m=[0.11] --set map.anterior_m=[0.22,0.27] --set map.vertical_m=[-0.05]"
                           " --set map.force_N=[20.0,30.0] --set map.null_space_nodes=12";
  const std::string liao = std::string(FESARM_LIAO_BINARY) + args;
  auto run = [&](const std::string& more, const std::string& log, const std::string& launcher = "") {
    return test::exit_code(launcher + liao + more + " > " + dir + "/" + log + " 2>&1");
  };
  REQUIRE(run(" --out " + dir + "/single", "single.log") == 0);
  const bool mpi = test::have_mpi();
  REQUIRE(run(" --out " + dir + "/p0 --shard 0/2 --set map.threads=1", "p0.log", mpi ? test::mpirun(2) : "") == 0);
  CHECK_FALSE(fs::exists(dir + "/p0/map.csv"));  // a shard computes its map points only
  REQUIRE(run(" --out " + dir + "/p1 --shard 1/2", "p1.log") == 0);
  REQUIRE(run(" --out " + dir + "/merged --merge " + dir + "/p0 " + dir + "/p1", "merged.log") == 0);
  for (const char* f : {"map.csv", "eigen.csv", "nullspace.csv", "activations.csv", "effective_config.toml"}) {
    INFO(f);
    CHECK(read_file(dir + "/single/" + f) == read_file(dir + "/merged/" + f));
  }
  const std::string map = read_file(dir + "/single/map.csv");
  CHECK(std::count(map.begin(), map.end(), '\n') == 5);  // header + 4 points
  // bad input: exit 2 naming the option
  CHECK(run(" --out " + dir + "/x --shard 0/2 --set map.enabled=false", "bad1.log") == 2);
  CHECK_THAT(read_file(dir + "/bad1.log"), Catch::Contains("map.enabled = false"));
  CHECK(run(" --out " + dir + "/y --merge " + dir + "/p0 " + dir + "/p1 --set map.null_space_nodes=13", "bad2.log") == 2);
  CHECK_THAT(read_file(dir + "/bad2.log"), Catch::Contains("different problem"));
  CHECK(run(" --out " + dir + "/z --merge " + dir + "/p0", "bad3.log") == 2);
  CHECK_THAT(read_file(dir + "/bad3.log"), Catch::Contains("none of the shards"));
  fs::remove_all(dir);
}
#endif
