add_library(fesarm_arm_models STATIC
  jagodnik2010_arm.cpp)
target_include_directories(fesarm_arm_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_arm_models PUBLIC fesarm::engine)
add_library(fesarm::arm_models ALIAS fesarm_arm_models)
# Further arm models add their own subdirectory here.
foreach(sub holzbaur2005 freeman)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND NOT sub IN_LIST FESARM_SKIP_SUBDIRS)
    add_subdirectory(${sub})
  endif()
endforeach()
