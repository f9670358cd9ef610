cmake_minimum_required(VERSION 3.25)
project(ballast VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Parallel discrete element engine for railway ballast research")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(BallastOptions)
include(BallastDependencies)
include(GNUInstallDirs)

add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(decomposition)
add_subdirectory(io/cli)

if(BALLAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BALLAST_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(BallastInstall)
