# io: scenario files (YAML), CSV outputs, LAMMPS data files, per-rank HDF5 snapshots and merge.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(io ${IO_SOURCES})
add_library(ballast::io ALIAS io)
target_include_directories(io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ballast>)
target_link_libraries(io PUBLIC engine PRIVATE yaml-cpp HDF5::HDF5 MPI::MPI_CXX ballast_warnings ballast_optimize)
# Provenance written into every snapshot: the engine version and the revision built from. The
# header is rewritten at every build (cmake/BallastRevision.cmake), only when its text changes, so
# a new commit rebuilds one file and an incremental build never keeps the last configure's revision.
set(ballast_build_info ${CMAKE_CURRENT_BINARY_DIR}/generated/io/build_info.hpp)
add_custom_target(ballast_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/build_info.hpp.in
          -DOUTPUT=${ballast_build_info} -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/BallastRevision.cmake
  BYPRODUCTS ${ballast_build_info}
  COMMENT "Provenance header (git revision)" VERBATIM)
add_dependencies(io ballast_build_info)
target_include_directories(io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(io PROPERTIES OUTPUT_NAME ballast_io POSITION_INDEPENDENT_CODE ON)
