# Sanitizer and fuzzer instrumentation of the whole build (issue 7).
#   -DFESARM_SANITIZE=address,undefined   scripts/test-sanitizers (gcc or clang)
#   -DFESARM_BUILD_FUZZERS=ON             scripts/fuzz (clang: libFuzzer)
# Any UBSan report aborts (no recovery), so a test that triggers one fails.
# Simbody, Ipopt and SUNDIALS are Debian's uninstrumented libraries: their
# memory is still checked by ASan's allocator, their code is not.
set(_fesarm_sanitizers "${FESARM_SANITIZE}")
if(FESARM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FESARM_BUILD_FUZZERS needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT _fesarm_sanitizers)
    set(_fesarm_sanitizers "address,undefined")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(_fesarm_sanitizers)
  add_compile_options(-fsanitize=${_fesarm_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${_fesarm_sanitizers})
endif()
