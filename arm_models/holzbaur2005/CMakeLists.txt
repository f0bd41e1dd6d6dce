# The 5-DoF Holzbaur 2005 arm (issue 4). The model file is found through
# FESARM_HOLZBAUR2005_DATA_DIR (the source data directory), never a
# hard-coded absolute path.
add_library(fesarm_holzbaur2005 STATIC
  osim_function.cpp
  osim_reader.cpp
  holzbaur2005_arm.cpp
  holzbaur2005_multibody.cpp
  arm_statics.cpp
  muscle_geometry.cpp)
target_include_directories(fesarm_holzbaur2005 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fesarm_holzbaur2005 PUBLIC fesarm::engine PRIVATE EXPAT::EXPAT)  # XML check before SimTK::Xml
target_compile_definitions(fesarm_holzbaur2005 PRIVATE
  FESARM_HOLZBAUR2005_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_library(fesarm::holzbaur2005 ALIAS fesarm_holzbaur2005)
