#include "studies/liao/liao_map_shard.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "engine/atomic_file.h"
#include "engine/bad_input.h"

namespace fesarm {

namespace {

const char* const kMagic = "fesarm_liao_map_shard";

void put(std::ostringstream& o, const std::vector<double>& v) {
  o << ' ' << v.size();
  char b[40];
  for (double x : v) {
    std::snprintf(b, sizeof b, " %.17g", x);  // round-trips every double (and nan, inf through strtod)
    o << b;
  }
}

struct ShardFile {
  ShardOption shard;
  std::size_t points = 0;
  std::map<std::size_t, std::pair<JobInput, JobOutput>> items;
};

ShardFile read_shard_file(const std::string& path) {
  std::istringstream in(read_file(path));
  auto bad = [&](const std::string& what) { return BadInput("--merge: '" + path + "': " + what); };
  std::string word;
  auto number = [&]() {
    if (!(in >> word)) throw bad("truncated");
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (*end != '\0') throw bad("not a number: '" + word + "'");
    return x;
  };
  auto count = [&]() {
    const double x = number();
    if (!(x >= 0.0 && x < 1e9) || x != static_cast<double>(static_cast<long>(x))) throw bad("bad count");
    return static_cast<std::size_t>(x);
  };
  auto vector = [&]() {
    std::vector<double> v(count());
    for (double& x : v) x = number();
    return v;
  };
  ShardFile f;
  int version = 0;
  if (!(in >> word >> version) || word != kMagic || version != 1) throw bad("not a version-1 Liao map shard");
  if (!(in >> word) || word != "shard") throw bad("no shard line");
  f.shard.index = static_cast<int>(count());
  f.shard.count = static_cast<int>(count());
  if (!(in >> word) || word != "points") throw bad("no points line");
  f.points = count();
  while (in >> word && word == "point") {
    const std::size_t i = count();
    JobInput x = vector();
    JobOutput y = vector();
    f.items[i] = {std::move(x), std::move(y)};
  }
  if (word != "end") throw bad("missing end marker (truncated file)");
  return f;
}

class StoredMap final : public BatchEvaluator {
 public:
  explicit StoredMap(std::vector<std::pair<JobInput, JobOutput>> items) : items_(std::move(items)) {}
  std::vector<JobOutput> map(const std::vector<JobInput>& inputs) override {
    if (inputs.size() != items_.size())
      throw BadInput("--merge: the shards hold " + std::to_string(items_.size()) + " map points, the config " +
                     std::to_string(inputs.size()));
    std::vector<JobOutput> out;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (items_[i].first != inputs[i])
        throw BadInput("--merge: map point " + std::to_string(i) + " of the shards is not the config's");
      out.push_back(items_[i].second);
    }
    return out;
  }
  int ranks() const override { return 1; }
  int threads_per_rank() const override { return 1; }

 private:
  std::vector<std::pair<JobInput, JobOutput>> items_;
};

}  // namespace

std::vector<JobInput> liao_map_inputs(const LiaoStudyConfig& cfg) {
  std::vector<JobInput> in;
  for (double x : cfg.map.lateral_m)
    for (double y : cfg.map.anterior_m)
      for (double z : cfg.map.vertical_m)
        for (double fN : cfg.map.force_N) in.push_back({x, y, z, fN});
  return in;
}

std::string liao_map_problem_text(const Config& config) {
  toml::table t = config.table();
  t.erase("output");
  if (toml::table* m = t["map"].as_table()) m->erase("threads");
  std::ostringstream o;
  o << "# what fesarm_liao's stability map depends on (the config without [output] and map.threads)\n" << t << '\n';
  return o.str();
}

std::size_t run_liao_map_shard(const LiaoStudyConfig& cfg, const ShardOption& shard, BatchEvaluator& points,
                               const std::string& dir, const std::string& problem_text) {
  const std::vector<JobInput> all = liao_map_inputs(cfg);
  std::vector<std::size_t> mine;
  std::vector<JobInput> inputs;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (shard.takes(i)) {
      mine.push_back(i);
      inputs.push_back(all[i]);
    }
  const std::vector<JobOutput> out = points.map(inputs);
  std::ostringstream o;
  o << kMagic << " 1\nshard " << shard.index << ' ' << shard.count << "\npoints " << all.size() << '\n';
  for (std::size_t k = 0; k < mine.size(); ++k) {
    o << "point " << mine[k];
    put(o, inputs[k]);
    put(o, out[k]);
    o << '\n';
  }
  o << "end\n";
  write_file_atomically(dir + "/map_shard.txt", o.str());
  mark_shard_done(dir, problem_text, shard);
  return mine.size();
}

std::unique_ptr<BatchEvaluator> merged_liao_map(const LiaoStudyConfig& cfg, const std::vector<std::string>& dirs,
                                                const std::string& problem_text) {
  const std::size_t points = liao_map_inputs(cfg).size();
  std::vector<std::pair<JobInput, JobOutput>> items(points);
  std::vector<std::string> from(points);
  for (const std::string& d : dirs) {
    check_shard_folder(d, problem_text, "fesarm_liao");
    const std::string path = (std::filesystem::path(d) / "map_shard.txt").string();
    if (!std::filesystem::exists(path)) throw BadInput("--merge '" + d + "': no map_shard.txt");
    const ShardFile f = read_shard_file(path);
    if (f.points != points)
      throw BadInput("--merge '" + d + "': a map of " + std::to_string(f.points) + " points, the config has " +
                     std::to_string(points));
    for (const auto& [i, item] : f.items) {
      if (i >= points) throw BadInput("--merge '" + d + "': map point " + std::to_string(i) + " out of range");
      if (!from[i].empty())
        throw BadInput("--merge '" + d + "': map point " + std::to_string(i) + " is also in '" + from[i] +
                       "' (a shard given twice?)");
      from[i] = d;
      items[i] = item;
    }
  }
  for (std::size_t i = 0; i < points; ++i)
    if (from[i].empty())
      throw BadInput("--merge: map point " + std::to_string(i) + " of " + std::to_string(points) +
                     " is in none of the shards (a shard missing?)");
  return std::make_unique<StoredMap>(std::move(items));
}

}  // namespace fesarm
