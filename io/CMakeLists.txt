# io: scenario files (YAML), CSV outputs, LAMMPS data files; later HDF5 snapshots.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(io ${IO_SOURCES})
add_library(ballast::io ALIAS io)
target_include_directories(io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ballast>)
target_link_libraries(io PUBLIC engine PRIVATE yaml-cpp ballast_warnings ballast_optimize)
set_target_properties(io PROPERTIES OUTPUT_NAME ballast_io POSITION_INDEPENDENT_CODE ON)
