# Writes the version header with the commit of the source tree as it is when the build runs,
# not when it was configured: a rebuild after a commit must not stamp runs with the old commit.
# "-dirty" when tracked files differ from that commit. configure_file leaves the header alone
# when nothing changed, so an unchanged tree recompiles nothing.
# Inputs (-D): SOURCE_DIR, OUTPUT, PROJECT_VERSION, CMAKE_BUILD_TYPE.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE JAMFLOW_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT JAMFLOW_GIT_COMMIT)
  set(JAMFLOW_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE changed ERROR_QUIET)
  if(changed EQUAL 1)
    string(APPEND JAMFLOW_GIT_COMMIT "-dirty")
  endif()
endif()
configure_file(${SOURCE_DIR}/cmake/version.hpp.in ${OUTPUT} @ONLY)
