# libFuzzer targets (issue 7). Only with -DFESARM_BUILD_FUZZERS=ON and clang;
# the whole build is then instrumented (see the top-level CMakeLists.txt).
# Run them with scripts/fuzz, which bounds the time and uses corpus/ as seeds.
foreach(target osim_reader config_reader)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_osim_reader PRIVATE fesarm::holzbaur2005)
target_link_libraries(fuzz_config_reader PRIVATE fesarm::studies)
