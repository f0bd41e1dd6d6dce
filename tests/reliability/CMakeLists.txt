# Bad-input tests that span layers (issue 7); the rest sit beside their code.
fesarm_add_test(test_bad_osim test_bad_osim.cpp)
target_link_libraries(test_bad_osim PRIVATE fesarm::holzbaur2005)
if(TARGET fesarm_liao)
  target_compile_definitions(test_bad_osim PRIVATE FESARM_LIAO_BINARY="$<TARGET_FILE:fesarm_liao>")
  add_dependencies(test_bad_osim fesarm_liao)
else()
  target_compile_definitions(test_bad_osim PRIVATE FESARM_LIAO_BINARY="")
endif()
