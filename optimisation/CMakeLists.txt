# Optimisers: Goffe/Corana simulated annealing, CMA-ES, a deterministic
# parallel-for, progress reports and exact text checkpoints
# (docs/optimisation.md).
add_library(fesarm_optimisation STATIC
  problem.cpp
  parallel.cpp
  random.cpp
  progress.cpp
  checkpoint.cpp
  simulated_annealing.cpp
  cmaes.cpp
  test_functions.cpp)
target_include_directories(fesarm_optimisation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_optimisation PUBLIC fesarm::engine)
add_library(fesarm::optimisation ALIAS fesarm_optimisation)
