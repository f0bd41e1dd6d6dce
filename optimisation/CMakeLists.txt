# Optimisers: Goffe/Corana simulated annealing, CMA-ES, a deterministic
# parallel-for, batches of jobs over threads or MPI ranks, progress reports
# and exact text checkpoints (docs/optimisation.md, docs/cluster.md).
if(FESARM_WITH_MPI)
  set(_fesarm_process_group process_group_mpi.cpp)
else()
  set(_fesarm_process_group process_group_serial.cpp)
endif()
add_library(fesarm_optimisation STATIC
  problem.cpp
  parallel.cpp
  batch_evaluator.cpp
  job_order.cpp
  process_group_common.cpp
  ${_fesarm_process_group}
  random.cpp
  counter_random.cpp
  progress.cpp
  checkpoint.cpp
  sa_step.cpp
  sa_speculation.cpp
  simulated_annealing.cpp
  cmaes.cpp
  test_functions.cpp)
target_include_directories(fesarm_optimisation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_optimisation PUBLIC fesarm::engine)
if(FESARM_WITH_MPI)
  # Only process_group_mpi.cpp includes <mpi.h>; the rest of fesarm never sees MPI.
  target_link_libraries(fesarm_optimisation PRIVATE MPI::MPI_CXX)
endif()
add_library(fesarm::optimisation ALIAS fesarm_optimisation)
