# Freeman et al. ILC of FES reaching (issue 6): study library + executable.
add_library(fesarm_freeman_ilc STATIC
  linear_design.cpp
  reference_trajectory.cpp
  impedance_assistance.cpp
  linearising_pd.cpp
  freeman_study.cpp
  ilc_trial.cpp
  ilc_run.cpp
  linearisation_check.cpp
  freeman_report.cpp
  engine_trial.cpp
  freeman_trial_message.cpp
  freeman_runs.cpp)
target_include_directories(fesarm_freeman_ilc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_freeman_ilc PUBLIC fesarm::freeman fesarm::engine fesarm::optimisation)
add_library(fesarm::freeman_ilc ALIAS fesarm_freeman_ilc)

# The library target fesarm_freeman (arm_models/freeman) owns the name, so
# the executable target is fesarm_freeman_cli with output name fesarm_freeman.
add_executable(fesarm_freeman_cli main.cpp)
set_target_properties(fesarm_freeman_cli PROPERTIES OUTPUT_NAME fesarm_freeman)
target_link_libraries(fesarm_freeman_cli PRIVATE fesarm::freeman_ilc fesarm::cli fesarm::optimisation)
