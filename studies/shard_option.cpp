#include "studies/shard_option.h"

#include <filesystem>
#include <locale>
#include <sstream>

#include "engine/atomic_file.h"
#include "engine/bad_input.h"

namespace fesarm {

ShardOption parse_shard_option(const std::string& text) {
  ShardOption s;
  char slash = 0;
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !(in >> std::ws).eof() || s.count < 1 || s.index < 0 ||
      s.index >= s.count)
    throw BadInput("--shard '" + text + "': expected I/N with 0 <= I < N, e.g. --shard 0/6");
  return s;
}

void mark_shard_done(const std::string& dir, const std::string& problem_text, const ShardOption& shard) {
  write_file_atomically(dir + "/problem.toml", problem_text);
  write_file_atomically(dir + "/shard_done.txt",
                        "shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + "\n");
}

void check_shard_folder(const std::string& dir, const std::string& problem_text, const std::string& program) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(dir) / "problem.toml"))
    throw BadInput("--merge '" + dir + "': not a shard folder of " + program + " (no problem.toml)");
  if (read_file((fs::path(dir) / "problem.toml").string()) != problem_text)
    throw BadInput("--merge '" + dir + "': made for a different problem (its problem.toml differs from this config's)");
  if (!fs::exists(fs::path(dir) / "shard_done.txt"))
    throw BadInput("--merge '" + dir + "': the shard has not finished (no shard_done.txt); re-run its command first");
}

}  // namespace fesarm
