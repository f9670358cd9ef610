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
# The io tests read and write snapshot layouts through the HDF5 wrapper (io/hdf5_file.hpp).
ballast_test_suite(io io engine HDF5::HDF5 MPI::MPI_CXX)

# cmake --install gives a package another project can find_package(ballast) and link.
add_test(NAME install.find_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.find_package PROPERTIES LABELS slow TIMEOUT 600)

# The provenance header follows the commit at every build (cmake/BallastRevision.cmake).
add_test(NAME cmake.build_revision
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_revision.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake.build_revision PROPERTIES LABELS unit TIMEOUT 60)

# MPI tests: one executable with an MPI-aware main, run under mpirun at 1 and 2 ranks (written to
# pass at any rank count; assertions are reduced over ranks so a failure on one fails all).
file(GLOB_RECURSE mpi_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/decomposition/*_test.cpp)
if(mpi_tests)
  add_executable(decomposition_tests ${mpi_tests} ${CMAKE_CURRENT_SOURCE_DIR}/decomposition/mpi_test_main.cpp)
  target_link_libraries(decomposition_tests PRIVATE decomposition io engine GTest::gtest ballast_warnings ballast_optimize)
  target_compile_definitions(decomposition_tests PRIVATE
    BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BALLAST_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  set(mpi_launch ${MPIEXEC_EXECUTABLE} --oversubscribe)
  execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(uid STREQUAL "0")
    list(APPEND mpi_launch --allow-run-as-root)
  endif()
  foreach(np 1 2)
    add_test(NAME decomposition.np${np} COMMAND ${mpi_launch} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:decomposition_tests>)
    set_tests_properties(decomposition.np${np} PROPERTIES LABELS mpi TIMEOUT 600 PROCESSORS ${np})
  endforeach()
endif()

# The chamber regression suite's CI case at 2 ranks against its stored references (the nightly
# `reduced` and `reduced_geocell` cases are run by hand: scenarios/chamber/README.md, "Regression suite").
if(DEFINED mpi_launch)
  add_test(NAME io.regress_tiny
           COMMAND ${mpi_launch} ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:ballast> regress
                   ${PROJECT_SOURCE_DIR}/scenarios/chamber/regression.yaml --only tiny
                   --output ${CMAKE_CURRENT_BINARY_DIR}/regress_tiny --overwrite)
  set_tests_properties(io.regress_tiny PROPERTIES LABELS "mpi;slow" TIMEOUT 900 PROCESSORS 2)
endif()

# Snapshots end to end at 2 ranks: run, merge, Python post-processing checks, refused merges. Needs
# a Python with h5py, numpy and matplotlib (Debian's python3-*; a pyenv python on PATH may lack them).
set(ballast_post_python "")
foreach(candidate python3 /usr/bin/python3)
  find_program(ballast_python_path NAMES ${candidate} NO_CACHE)
  if(ballast_python_path)
    execute_process(COMMAND ${ballast_python_path} -c "import h5py, numpy, matplotlib"
                    RESULT_VARIABLE ballast_python_ok OUTPUT_QUIET ERROR_QUIET)
    if(ballast_python_ok EQUAL 0)
      set(ballast_post_python ${ballast_python_path})
      break()
    endif()
  endif()
  unset(ballast_python_path)
endforeach()
if(ballast_post_python)
  add_test(NAME io.snapshot_pipeline
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/snapshot_pipeline.sh $<TARGET_FILE:ballast> ${ballast_post_python}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(io.snapshot_pipeline PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2)
  # Restart on another rank count, after SIGKILL and after SIGTERM (process-level faults).
  add_test(NAME io.restart_faults
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/restart_faults.sh $<TARGET_FILE:ballast> ${ballast_post_python}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(io.restart_faults PROPERTIES LABELS "mpi;slow" TIMEOUT 600 PROCESSORS 2 RUN_SERIAL TRUE)
  # The chamber folder's analysis scripts (cycle_envelope.py, chamber_summary.py, geocell_tear.py).
  add_test(NAME scenarios.chamber_scripts
           COMMAND ${ballast_post_python} ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/chamber/test_chamber_scripts.py)
  set_tests_properties(scenarios.chamber_scripts PROPERTIES LABELS unit TIMEOUT 60)
else()
  message(WARNING "no python3 with h5py, numpy and matplotlib: io.snapshot_pipeline is not built "
                  "(apt-get install python3-h5py python3-numpy python3-matplotlib)")
endif()

# Weak scaling with oversubscribed ranks (1, 2, 4, 8): exact sphere and bond counts at every size.
add_test(NAME decomposition.weak_scaling
         COMMAND ${PROJECT_SOURCE_DIR}/bench/scaling/weak.sh $<TARGET_FILE:ballast>)
set_tests_properties(decomposition.weak_scaling PROPERTIES LABELS "mpi;slow" TIMEOUT 600)
