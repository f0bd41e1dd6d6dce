find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)

add_library(fesarm_test_main STATIC test_main.cpp)
target_link_libraries(fesarm_test_main PUBLIC Catch2::Catch2)

# fesarm_add_test(NAME src...): one Catch2 executable, each TEST_CASE a ctest test.
function(fesarm_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fesarm_test_main fesarm::studies)
  target_compile_definitions(${name} PRIVATE
    FESARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FESARM_BINARY="$<TARGET_FILE:fesarm>")
  add_dependencies(${name} fesarm)
  # A TEST_CASE tagged [slow] (over ~10 s in a Release build) gets the ctest
  # label `slow`: CI runs it in the plain build only, not under the sanitizers
  # (.ci/run), where it would take minutes.
  catch_discover_tests(${name} TEST_SPEC "~[slow]~[.]"
    TEST_LIST ${name}_fast_tests PROPERTIES TIMEOUT 600)
  catch_discover_tests(${name} TEST_SPEC "[slow]~[.]"
    TEST_LIST ${name}_slow_tests PROPERTIES TIMEOUT 900 LABELS slow)
endfunction()

# Areas owned by other work items add their own subdirectory.
foreach(sub optimisation holzbaur2005 liao freeman jagodnik2010 reliability study mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND NOT sub IN_LIST FESARM_SKIP_SUBDIRS)
    add_subdirectory(${sub})
  endif()
endforeach()

fesarm_add_test(test_muscles test_muscles.cpp test_new_muscle_model.cpp test_recruitment_curve.cpp
  test_muscle_library.cpp test_ding2003.cpp test_fes_fatigue_reaching.cpp)
fesarm_add_test(test_planar_arm test_planar_arm.cpp test_pin_tree.cpp test_added_inertia.cpp test_arm_jacobian.cpp)
fesarm_add_test(test_cvode_with_simbody test_cvode_with_simbody.cpp)
target_link_libraries(test_cvode_with_simbody PRIVATE ${CMAKE_DL_LIBS})
fesarm_add_test(test_dense_lu_solver test_dense_lu_solver.cpp test_fixed_size_vector_ops.cpp test_bordered_lu_solver.cpp)
fesarm_add_test(test_config test_config.cpp)
fesarm_add_test(test_simulate_arms test_simulate_arms.cpp)

# The fuzz targets' committed inputs, replayed in every build (tests/fuzz/).
foreach(target osim_reader:osim config_reader:config)
  string(REPLACE ":" ";" pair ${target})
  list(GET pair 0 name)
  list(GET pair 1 dir)
  fesarm_add_test(test_fuzz_${name} fuzz/fuzz_${name}.cpp fuzz/replay_corpus.cpp)
  target_compile_definitions(test_fuzz_${name} PRIVATE
    FESARM_FUZZ_NAME="${name}"
    FESARM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${dir}"
    FESARM_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${dir}")
endforeach()
target_link_libraries(test_fuzz_osim_reader PRIVATE fesarm::holzbaur2005)
