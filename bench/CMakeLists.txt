# Benchmarks (build with -DCMAKE_BUILD_TYPE=Release; see bench/RESULTS.md).
foreach(sub holzbaur2005)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
