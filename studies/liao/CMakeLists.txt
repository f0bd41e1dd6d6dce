# Liao et al. stability-constrained FES force control (issue 5).
add_library(fesarm_liao_lib STATIC
  ${PROJECT_SOURCE_DIR}/muscles/short_range_stiffness.cpp
  ${PROJECT_SOURCE_DIR}/optimisation/ipopt_problem.cpp
  ${PROJECT_SOURCE_DIR}/optimisation/dense_ma27.cpp
  ${PROJECT_SOURCE_DIR}/optimisation/ipopt_clock.cpp
  liao_task.cpp
  liao_reach.cpp
  liao_stiffness.cpp
  liao_nullspace.cpp
  liao_controllers.cpp
  liao_study.cpp
  liao_map_message.cpp
  liao_map_shard.cpp)
target_include_directories(fesarm_liao_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fesarm_liao_lib PRIVATE FESARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fesarm_liao_lib PUBLIC fesarm::cli fesarm::optimisation fesarm::holzbaur2005 fesarm::engine PkgConfig::IPOPT)
add_library(fesarm::liao ALIAS fesarm_liao_lib)

add_executable(fesarm_liao main.cpp)
target_link_libraries(fesarm_liao PRIVATE fesarm::liao fesarm::cli)
target_compile_definitions(fesarm_liao PRIVATE FESARM_LIAO_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_liao.py")
