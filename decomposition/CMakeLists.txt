# decomposition: the MPI side: reductions over ranks, and (issue 7) domain decomposition.
file(GLOB DECOMPOSITION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(decomposition ${DECOMPOSITION_SOURCES})
add_library(ballast::decomposition ALIAS decomposition)
target_include_directories(decomposition PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ballast>)
target_link_libraries(decomposition PUBLIC engine MPI::MPI_CXX PRIVATE metis ballast_warnings ballast_optimize)
set_target_properties(decomposition PROPERTIES OUTPUT_NAME ballast_decomposition
                      POSITION_INDEPENDENT_CODE ON)
