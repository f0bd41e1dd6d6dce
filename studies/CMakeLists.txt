# The command-line front matter shared by every executable: output directory
# (lock, stale results), exit codes, CLI11 and exception mapping.
add_library(fesarm_cli STATIC command_line.cpp output_directory.cpp stop_signal.cpp shard_option.cpp)
target_include_directories(fesarm_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_cli PUBLIC fesarm::engine CLI11::CLI11)
add_library(fesarm::cli ALIAS fesarm_cli)

add_library(fesarm_studies STATIC
  jagodnik2010/reaching_metrics.cpp
  jagodnik2010/reach_config.cpp
  jagodnik2010/controller_structure.cpp
  jagodnik2010/reaching_tasks.cpp
  jagodnik2010/trial_evaluation.cpp
  jagodnik2010/trial_message.cpp
  jagodnik2010/study_translation.cpp
  jagodnik2010/seed_agreement.cpp
  study/seed_agreement.cpp
  jagodnik2010/study.cpp
  optimiser_config.cpp
  problem_file.cpp
  plot_script.cpp
  study/gain_layout.cpp
  study/cost_terms.cpp
  study/study_config.cpp
  study/study_trials.cpp
  study/study_jobs.cpp
  study/study_optimisation.cpp
  study/study_ranks.cpp
  study/scripted_study.cpp
  reach_run.cpp
  simulate_command.cpp
  simulate_arms/muscle_config.cpp
  simulate_arms/run_outputs.cpp
  simulate_arms/simulate_arms.cpp
  simulate_arms/holzbaur_simulate.cpp
  simulate_arms/freeman_simulate.cpp
  simulate_arms/stick_figure.cpp
  animate_command.cpp
  fes_fatigue/repeated_reaches.cpp
  fes_fatigue/freeman_fatigue.cpp)
target_include_directories(fesarm_studies PUBLIC ${PROJECT_SOURCE_DIR})
# The study calls its plotting script from the source tree.
target_compile_definitions(fesarm_studies PRIVATE FESARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# simulate_arms/: every arm of `fesarm simulate` (issue 24)
target_link_libraries(fesarm_studies PUBLIC fesarm::cli fesarm::optimisation fesarm::arm_models fesarm::holzbaur2005
                      fesarm_freeman_ilc fesarm::engine)
add_library(fesarm::studies ALIAS fesarm_studies)

# `fesarm inspect` (Holzbaur 2005 arm geometry and statics).
add_library(fesarm_inspect STATIC inspect_command.cpp)
target_include_directories(fesarm_inspect PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_inspect PUBLIC fesarm::holzbaur2005 fesarm::engine)

add_executable(fesarm fesarm_main.cpp)
target_link_libraries(fesarm PRIVATE fesarm::studies fesarm_inspect fesarm::cli)

# FES fatigue over repeated movements (issue 29): Jagodnik PD and Freeman ILC.
add_executable(fesarm_fes_fatigue fes_fatigue/main.cpp)
set_target_properties(fesarm_fes_fatigue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fes_fatigue)
target_link_libraries(fesarm_fes_fatigue PRIVATE fesarm::studies fesarm::cli)

# Further studies add their own subdirectory (library + executable).
foreach(sub freeman_ilc liao)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND NOT sub IN_LIST FESARM_SKIP_SUBDIRS)
    add_subdirectory(${sub})
  endif()
endforeach()
