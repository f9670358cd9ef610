# A downstream project: finds the installed ballast package and links the engine.
cmake_minimum_required(VERSION 3.25)
project(ballast_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(ballast REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ballast::engine)
