# io: scenario files (YAML), CSV outputs, LAMMPS data files, per-rank HDF5 snapshots and merge.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(io ${IO_SOURCES})
add_library(ballast::io ALIAS io)
target_include_directories(io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ballast>)
target_link_libraries(io PUBLIC engine PRIVATE yaml-cpp HDF5::HDF5 MPI::MPI_CXX ballast_warnings ballast_optimize)
# Provenance written into every snapshot: the engine version and the revision configured from.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ballast_git_revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE ballast_git_result ERROR_QUIET)
if(NOT ballast_git_result EQUAL 0 OR ballast_git_revision STREQUAL "")
  set(ballast_git_revision "unknown")
endif()
# A generated header (rewritten only when its text changes), so a new commit rebuilds one file.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/io/build_info.hpp @ONLY)
target_include_directories(io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(io PROPERTIES OUTPUT_NAME ballast_io POSITION_INDEPENDENT_CODE ON)
