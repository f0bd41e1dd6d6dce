# Third-party dependencies, all from Debian packages (see .ci/install-deps).

# NDEBUG MUST NOT BE DEFINED. Debian's Simbody 3.7 was compiled without
# NDEBUG, and Simbody's inline header code (StateImpl, ListOfDependents, ...)
# differs under NDEBUG; a TU built with -DNDEBUG emits weak inline symbols
# that interpose the library's and crash in realizeTopology(). So every
# configuration drops -DNDEBUG; Eigen's own assertions are switched off in
# optimised builds with EIGEN_NO_DEBUG instead.
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()
add_compile_definitions($<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(SUNDIALS 6 REQUIRED CONFIG)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(tomlplusplus 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(EXPAT REQUIRED)  # the .osim reader checks well-formedness before SimTK::Xml
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)

# LINK ORDER MATTERS. Simbody 3.7's libSimTKmath exports an old bundled
# SUNDIALS (N_V*, Dense*, ... with the same names as SUNDIALS 6). The first
# library on the link line (= first DT_NEEDED) wins symbol lookup, so every
# binary must see the SUNDIALS 6 libraries *before* Simbody's. All fesarm
# targets therefore link Simbody only through this interface target, which
# lists SUNDIALS first. tests/test_cvode_with_simbody.cpp guards this.
add_library(fesarm_thirdparty INTERFACE)
target_link_libraries(fesarm_thirdparty INTERFACE
  SUNDIALS::cvode_shared
  SUNDIALS::arkode_shared
  SUNDIALS::ida_shared
  SUNDIALS::kinsol_shared
  SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared
  SUNDIALS::generic_shared
  SimTKsimbody SimTKmath SimTKcommon
  Eigen3::Eigen
  Threads::Threads)
# Keep the DT_NEEDED entries even if the linker was told --as-needed.
target_link_options(fesarm_thirdparty INTERFACE "LINKER:--no-as-needed")
add_library(fesarm::thirdparty ALIAS fesarm_thirdparty)
