// Replays a fuzz target's committed inputs (corpus/ and regressions/) as an
// ordinary Catch2 test, so every build runs them, the sanitizer build under
// ASan/UBSan included. The target's own checks abort on a violation.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST_CASE("fuzz_" FESARM_FUZZ_NAME "_corpus_replays_without_findings", "[fuzz]") {
  int replayed = 0;
  for (const char* dir : {FESARM_FUZZ_CORPUS, FESARM_FUZZ_REGRESSIONS}) {
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (!entry.is_regular_file() || entry.path().filename().string()[0] == '.') continue;
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO(entry.path().string());
      CHECK(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()) == 0);
      ++replayed;
    }
  }
  CHECK(replayed > 0);  // an empty corpus would make this test vacuous
}
