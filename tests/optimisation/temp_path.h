#pragma once
// A fresh path for a test's checkpoint file (removed first, if left over).
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace fesarm::test {
inline std::string temp_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("fesarm_opt_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove(p);
  return p.string();
}
}  // namespace fesarm::test
