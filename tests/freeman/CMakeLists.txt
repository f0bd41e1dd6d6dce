fesarm_add_test(test_freeman test_freeman_arm.cpp)
target_link_libraries(test_freeman PRIVATE fesarm::freeman)
