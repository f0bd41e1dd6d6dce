fesarm_add_test(test_freeman test_freeman_arm.cpp test_freeman_ilc.cpp test_freeman_parts.cpp test_freeman_resume.cpp
  test_freeman_targets.cpp test_freeman_engine.cpp test_freeman_speed.cpp minimal_coordinate_plant.cpp)
target_link_libraries(test_freeman PRIVATE fesarm::freeman fesarm::freeman_ilc)
target_compile_definitions(test_freeman PRIVATE FREEMAN_BINARY="$<TARGET_FILE:fesarm_freeman_cli>")
add_dependencies(test_freeman fesarm_freeman_cli)
