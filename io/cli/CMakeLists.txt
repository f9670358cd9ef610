# The `ballast` command: run, check, merge, calibrate, loop.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ballast ${CLI_SOURCES})
target_link_libraries(ballast PRIVATE io decomposition engine ballast_warnings ballast_optimize)
# `ballast loop` draws its figures with io/python/plot_loop.py (Debian's python3-matplotlib).
target_compile_definitions(ballast PRIVATE BALLAST_PYTHON_DIR="${PROJECT_SOURCE_DIR}/io/python")
