fesarm_add_test(test_freeman test_freeman_arm.cpp test_freeman_ilc.cpp)
target_link_libraries(test_freeman PRIVATE fesarm::freeman fesarm::freeman_ilc)
