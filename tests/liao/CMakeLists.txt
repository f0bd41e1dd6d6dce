fesarm_add_test(test_liao test_liao.cpp)
target_link_libraries(test_liao PRIVATE fesarm::liao)
fesarm_add_test(test_ipopt_problem test_ipopt_problem.cpp)
target_link_libraries(test_ipopt_problem PRIVATE fesarm::liao)
