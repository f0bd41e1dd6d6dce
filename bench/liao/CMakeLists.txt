add_executable(bench_liao_solve bench_liao_solve.cpp)
target_link_libraries(bench_liao_solve PRIVATE fesarm::liao)
target_compile_definitions(bench_liao_solve PRIVATE FESARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
