add_library(fesarm_engine STATIC
  integrator.cpp
  sundials_integrators.cpp
  arkode_integrator.cpp
  bordered_lu_solver.cpp
  dense_lu_solver.cpp
  fixed_size_vector_ops.cpp
  model.cpp
  pin_tree.cpp
  forward_dynamics.cpp
  stick_slip_friction.cpp
  arm_system.cpp
  arm_system_jacobian.cpp
  coordinate_arm_system.cpp
  model_coordinates.cpp
  added_inertia.cpp
  constraint_projection.cpp
  reduced_dynamics.cpp
  pd_controller.cpp
  simulate.cpp
  trajectory.cpp
  atomic_file.cpp
  input_file.cpp
  nearest_name.cpp
  config_reader.cpp)
target_include_directories(fesarm_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_engine PUBLIC fesarm::muscles fesarm::thirdparty tomlplusplus::tomlplusplus)
add_library(fesarm::engine ALIAS fesarm_engine)
