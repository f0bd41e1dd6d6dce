# Optimisers (simulated annealing, CMA-ES, Ipopt wrappers). Filled by the
# optimisation issue; an interface library until then.
add_library(fesarm_optimisation INTERFACE)
target_include_directories(fesarm_optimisation INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_optimisation INTERFACE fesarm::engine)
add_library(fesarm::optimisation ALIAS fesarm_optimisation)
