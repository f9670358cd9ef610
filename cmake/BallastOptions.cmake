# Build options and compiler flags shared by every target.
option(BALLAST_BUILD_TESTS "Build the test suite" ON)
option(BALLAST_BUILD_BENCH "Build the benchmarks" ON)
# -march=native only where the binary stays on the machine that built it (the default here);
# turn it off for packages or binaries copied to other nodes.
option(BALLAST_NATIVE "Tune Release builds for the building machine (-march=native)" ON)

add_library(ballast_warnings INTERFACE)
target_compile_options(ballast_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wconversion -Wno-sign-conversion -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)

add_library(ballast_optimize INTERFACE)
target_compile_options(ballast_optimize INTERFACE
  $<$<CONFIG:Release>:-O3>
  $<$<AND:$<CONFIG:Release>,$<BOOL:${BALLAST_NATIVE}>>:-march=native>)
