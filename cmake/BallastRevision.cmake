# Run at every build (cmake -P, from io/CMakeLists.txt): writes the provenance header with the
# revision the sources are at now, not the one of the last configure. configure_file leaves the
# header untouched when its text is unchanged, so an unchanged revision rebuilds nothing.
# Inputs: SOURCE_DIR, INPUT, OUTPUT, VERSION.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE ballast_git_revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE ballast_git_result ERROR_QUIET)
if(NOT ballast_git_result EQUAL 0 OR ballast_git_revision STREQUAL "")
  set(ballast_git_revision "unknown")
else()
  # Uncommitted changes to tracked files: the binary is not that commit.
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE ballast_git_status OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT ballast_git_status STREQUAL "")
    string(APPEND ballast_git_revision "-dirty")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${INPUT} ${OUTPUT} @ONLY)
