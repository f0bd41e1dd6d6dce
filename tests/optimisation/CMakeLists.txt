fesarm_add_test(test_optimisation
  test_parallel.cpp
  test_job_order.cpp
  test_checkpoint.cpp
  test_simulated_annealing.cpp
  test_cmaes.cpp
  test_counter_random.cpp
  test_sa_speculation.cpp)
