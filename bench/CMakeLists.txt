# Benchmarks (build with -DCMAKE_BUILD_TYPE=Release; see bench/RESULTS.md).
add_executable(bench_planar bench_planar.cpp)
target_link_libraries(bench_planar PRIVATE fesarm::arm_models fesarm::engine)

foreach(sub holzbaur2005 liao)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND NOT sub IN_LIST FESARM_SKIP_SUBDIRS)
    add_subdirectory(${sub})
  endif()
endforeach()

add_executable(bench_jagodnik_cost bench_jagodnik_cost.cpp)
target_link_libraries(bench_jagodnik_cost PRIVATE fesarm::studies)

add_executable(bench_freeman_rhs bench_freeman_rhs.cpp)
target_link_libraries(bench_freeman_rhs PRIVATE fesarm::freeman fesarm::engine)
add_executable(bench_muscles bench_muscles.cpp)
target_link_libraries(bench_muscles PRIVATE fesarm::arm_models fesarm::engine)

# The MPI path's costs (bench/RESULTS.md "Scale-out"); also runs as one process.
add_executable(bench_mpi bench_mpi.cpp)
target_link_libraries(bench_mpi PRIVATE fesarm::studies)

# One default Freeman ILC trial (issue 26), before/after settings side by side.
add_executable(bench_freeman_trial bench_freeman_trial.cpp)
target_link_libraries(bench_freeman_trial PRIVATE fesarm::freeman_ilc)
target_compile_definitions(bench_freeman_trial PRIVATE FESARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
