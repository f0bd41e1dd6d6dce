#include <cmath>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "optimisation/checkpoint.h"
#include "optimisation/random.h"

using namespace fesarm;
using Catch::Matchers::Contains;

TEST_CASE("doubles survive the checkpoint text exactly", "[optimisation][checkpoint]") {
  Rng rng(7);
  std::vector<double> values = {0.0, -0.0, 1.0, -2.5, 0.1, 1e-310, -4.9e-324,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 1000; ++i) values.push_back((uniform01(rng) - 0.5) * std::pow(10.0, i % 40 - 20));
  for (double v : values) {
    const double back = parse_double(format_double(v));
    CHECK(std::signbit(back) == std::signbit(v));
    CHECK((back == v || (std::isnan(back) && std::isnan(v))));
  }
  CHECK(std::isnan(parse_double(format_double(std::nan("")))));
  CHECK(format_double(-2.0) == "-0x1p+1");
  CHECK_THROWS_AS(parse_double("1.5"), std::invalid_argument);
  CHECK_THROWS_AS(parse_double("0x1.8p+1junk"), std::invalid_argument);
  CHECK_THROWS_AS(parse_double(""), std::invalid_argument);
}

TEST_CASE("the random generator state round-trips through text", "[optimisation][checkpoint]") {
  Rng a(123);
  for (int i = 0; i < 1000; ++i) a();
  Rng b = rng_from_text(rng_to_text(a));
  for (int i = 0; i < 100; ++i) CHECK(a() == b());
  CHECK_THROWS_AS(rng_from_text("1 2 3"), std::invalid_argument);
}

namespace {
std::string sample_text() {
  CheckpointWriter w("demo");
  w.add_fingerprint({{"dimension", "2"}, {"seed", "5"}});
  w.add("state.x", Eigen::VectorXd(Eigen::Vector2d(0.1, -3.0)));
  w.add("state.count", 42LL);
  w.add("state.m", Eigen::MatrixXd(Eigen::Matrix2d::Identity()));
  return w.text();
}
}  // namespace

TEST_CASE("checkpoint writer and reader round trip", "[optimisation][checkpoint]") {
  const CheckpointReader r("mem", sample_text(), "demo");
  CHECK(r.get_vector("state.x", 2) == Eigen::Vector2d(0.1, -3.0));
  CHECK(r.get_int("state.count") == 42);
  CHECK(r.get_matrix("state.m", 2, 2) == Eigen::Matrix2d::Identity());
  CHECK_NOTHROW(r.require_fingerprint({{"dimension", "2"}, {"seed", "5"}}));
  CHECK_THROWS_WITH(r.get_vector("state.x", 3), Contains("'mem'") && Contains("state.x"));
  CHECK_THROWS_WITH(r.get_int("state.nothing"), Contains("state.nothing") && Contains("missing"));
}

TEST_CASE("a mismatched fingerprint names the file and the field", "[optimisation][checkpoint]") {
  const CheckpointReader r("run.ckpt", sample_text(), "demo");
  CHECK_THROWS_AS(r.require_fingerprint({{"dimension", "2"}, {"seed", "6"}}), CheckpointError);
  CHECK_THROWS_WITH(r.require_fingerprint({{"dimension", "2"}, {"seed", "6"}}),
                    Contains("run.ckpt") && Contains("fingerprint.seed") && Contains("'5'") &&
                        Contains("'6'"));
  CHECK_THROWS_WITH(r.require_fingerprint({{"dimension", "2"}}), Contains("fingerprint fields"));
  CHECK_THROWS_WITH(r.require_fingerprint({{"dimension", "2"}, {"seed", "5"}, {"rt", "1"}}),
                    Contains("fingerprint.rt") && Contains("missing"));
}

TEST_CASE("damaged checkpoints are rejected with a clear error", "[optimisation][checkpoint]") {
  const std::string good = sample_text();
  // One changed digit: the checksum no longer matches.
  std::string edited = good;
  edited[edited.find("42")] = '7';
  CHECK_THROWS_WITH(CheckpointReader("f.ckpt", edited, "demo"),
                    Contains("f.ckpt") && Contains("corrupted") && Contains("checksum"));
  // Truncated.
  CHECK_THROWS_WITH(CheckpointReader("f.ckpt", good.substr(0, good.size() / 2), "demo"),
                    Contains("f.ckpt") && Contains("corrupted"));
  // Not a checkpoint at all / wrong version / wrong algorithm.
  CHECK_THROWS_WITH(CheckpointReader("f.ckpt", "hello\n", "demo"),
                    Contains("not an optimiser checkpoint"));
  std::string v2 = good;
  v2.replace(v2.find(" 1\n"), 3, " 2\n");
  CHECK_THROWS_WITH(CheckpointReader("f.ckpt", v2, "demo"), Contains("format version '2'"));
  CHECK_THROWS_WITH(CheckpointReader("f.ckpt", good, "other"), Contains("written by 'demo'"));
  CHECK_THROWS_WITH(CheckpointReader::from_file("/nonexistent/dir/x.ckpt", "demo"),
                    Contains("/nonexistent/dir/x.ckpt"));
}
