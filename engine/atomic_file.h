#pragma once
// Write a file atomically: to a temporary next to it, then rename. A reader
// (or a killed run) never sees a half-written result.
#include <string>

namespace fesarm {
// Throws std::runtime_error naming the path on any I/O failure.
void write_file_atomically(const std::string& path, const std::string& contents);
std::string read_file(const std::string& path);  // throws naming the path
}  // namespace fesarm
