# Tests mirror the source folders. Files named *_slow_test.cpp go into a separate executable
# labelled `slow`; everything else is a unit test (label `unit`, under a minute in all).
include(GoogleTest)

function(ballast_test_suite module)
  file(GLOB_RECURSE all_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  set(unit_tests ${all_tests})
  list(FILTER unit_tests EXCLUDE REGEX "_slow_test\\.cpp$")
  set(slow_tests ${all_tests})
  list(FILTER slow_tests INCLUDE REGEX "_slow_test\\.cpp$")
  foreach(kind unit slow)
    if(kind STREQUAL unit)
      set(srcs ${unit_tests})
      set(target ${module}_tests)
    else()
      set(srcs ${slow_tests})
      set(target ${module}_slow_tests)
    endif()
    if(NOT srcs)
      continue()
    endif()
    add_executable(${target} ${srcs})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main
                          ballast_warnings ballast_optimize)
    target_compile_definitions(${target} PRIVATE
      BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      BALLAST_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
    gtest_discover_tests(${target} PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

ballast_test_suite(engine engine)
ballast_test_suite(io io engine)

# cmake --install gives a package another project can find_package(ballast) and link.
add_test(NAME install.find_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.find_package PROPERTIES LABELS slow TIMEOUT 600)
