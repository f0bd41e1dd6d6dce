fesarm_add_test(test_liao test_liao.cpp)
target_link_libraries(test_liao PRIVATE fesarm::liao)
fesarm_add_test(test_ipopt_problem test_ipopt_problem.cpp test_dense_ma27.cpp)
target_link_libraries(test_ipopt_problem PRIVATE fesarm::liao)

# issue 23: a task out of the arm's reach inside its joint ranges exits 2 and
# names the task keys and the distance (the printed x_des, 6.3 cm).
add_test(NAME liao_out_of_reach_exits_2
  COMMAND sh -c "out=$($<TARGET_FILE:fesarm_liao> ${PROJECT_SOURCE_DIR}/configs/liao_push.toml --out \"$TMPDIR/fesarm_liao_reach_test\" --set 'task.target_m=[0.0, 0.27, -0.05]' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'task.target_m = \\[0, 0.27, -0.05\\]' && echo \"$out\" | grep -q 'out of reach by 0.06'")
set_tests_properties(liao_out_of_reach_exits_2 PROPERTIES TIMEOUT 120 ENVIRONMENT "TMPDIR=/tmp")
# its own binary: it defines ma27bd_ for the whole process (a foreign MA27)
fesarm_add_test(test_foreign_ma27 test_foreign_ma27.cpp)
target_link_libraries(test_foreign_ma27 PRIVATE fesarm::liao)
