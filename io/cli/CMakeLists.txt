# The `ballast` command: run, check (and later merge, report, calibrate, loop).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ballast ${CLI_SOURCES})
target_link_libraries(ballast PRIVATE io decomposition engine ballast_warnings ballast_optimize)
