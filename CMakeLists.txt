cmake_minimum_required(VERSION 3.18)
project(fesarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(FESARM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FESARM_BUILD_BENCH "Build the benchmarks" ON)
set(FESARM_SKIP_SUBDIRS "" CACHE STRING "optional model/study/test subdirectories to leave out (;-list)")

include(cmake/Dependencies.cmake)

# Layers; dependencies point down:
#   studies -> optimisation -> engine -> muscles ;  arm_models -> engine
add_subdirectory(muscles)
add_subdirectory(engine)
add_subdirectory(arm_models)
add_subdirectory(optimisation)
add_subdirectory(studies)
if(FESARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FESARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
