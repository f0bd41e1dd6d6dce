#pragma once
// --shard I/N of a job array (issue 27, docs/cluster.md): task I of N takes
// the independent items i with i % N == I into its own folder and marks it
// finished; a later --merge DIR... run takes every shard's items. The
// shard folder holds problem.toml (the text the items depend on, compared
// at the merge) and shard_done.txt (written last).
#include <cstddef>
#include <string>

namespace fesarm {

struct ShardOption {
  int index = 0, count = 1;
  bool takes(std::size_t item) const { return item % static_cast<std::size_t>(count) == static_cast<std::size_t>(index); }
};

// "I/N" with 0 <= I < N; throws BadInput naming --shard and the value.
ShardOption parse_shard_option(const std::string& text);

// After a shard's items are written: problem.toml, then shard_done.txt.
void mark_shard_done(const std::string& dir, const std::string& problem_text, const ShardOption& shard);

// At --merge: throws BadInput naming `dir` unless it is a finished shard
// folder (shard_done.txt) made for problem_text.
void check_shard_folder(const std::string& dir, const std::string& problem_text, const std::string& program);

}  // namespace fesarm
