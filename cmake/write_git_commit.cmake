# Script mode (cmake -DSOURCE_DIR=... -DOUT=... -P write_git_commit.cmake), run at every build: writes OUT,
# the header that defines TOWSIM_GIT_COMMIT, from the source tree's commit, and only when the commit changed,
# so that a build after a new commit records it (a value taken at configure time went stale) and a build
# without one recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
endif()
set(text "// Generated at build time by cmake/write_git_commit.cmake.\n#pragma once\n#define TOWSIM_GIT_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
