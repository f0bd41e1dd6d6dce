fesarm_add_test(test_liao test_liao.cpp)
target_link_libraries(test_liao PRIVATE fesarm::liao)
