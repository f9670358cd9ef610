# engine: particles, contact and bond laws, neighbour search, walls, integration, scenarios.
# Knows nothing of MPI, HDF5 or YAML.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(engine ${ENGINE_SOURCES})
add_library(ballast::engine ALIAS engine)
target_include_directories(engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ballast>)
target_link_libraries(engine PUBLIC Eigen3::Eigen PRIVATE ballast_warnings ballast_optimize)
set_target_properties(engine PROPERTIES OUTPUT_NAME ballast_engine POSITION_INDEPENDENT_CODE ON)
