# Script mode (cmake -DSOURCE_DIR=... -DOUT=... -P write_git_commit.cmake), run at every build: writes OUT,
# the header that defines TOWSIM_GIT_COMMIT, from the source tree's commit (marked dirty with a digest of
# uncommitted changes), and only when that changed,
# so that a build after a new commit records it (a value taken at configure time went stale) and a build
# without one recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  # No git (a source archive): a digest of the sources stands for the commit, so that builds of different
  # sources still differ in their resume fingerprints (all of them read "unknown" before).
  file(GLOB_RECURSE sources ${SOURCE_DIR}/engine/*.cpp ${SOURCE_DIR}/engine/*.hpp ${SOURCE_DIR}/engine/*.txt
       ${SOURCE_DIR}/cmake/*.cmake ${SOURCE_DIR}/CMakeLists.txt)
  list(SORT sources)
  set(sums "")
  foreach(f ${sources})
    file(SHA1 ${f} sum)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    string(APPEND sums "${rel} ${sum}\n")
  endforeach()
  string(SHA1 digest "${sums}")
  string(SUBSTRING "${digest}" 0 12 digest)
  set(commit "unversioned-${digest}")
else()
  # A build of a tree with uncommitted changes is not the commit's: it is marked dirty, with a digest of the
  # changes, so that two such builds differ (a study's resume takes the build into each case's fingerprint).
  execute_process(COMMAND git diff HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE diff ERROR_QUIET)
  if(diff)
    string(SHA1 digest "${diff}")
    string(SUBSTRING "${digest}" 0 8 digest)
    set(commit "${commit}-dirty-${digest}")
  endif()
endif()
set(text "// Generated at build time by cmake/write_git_commit.cmake.\n#pragma once\n#define TOWSIM_GIT_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
