# towsim_git_commit_header(DIR): the target towsim_git_commit, run at every build, keeps
# DIR/towsim/git_commit.hpp (TOWSIM_GIT_COMMIT) at the source tree's commit (cmake/write_git_commit.cmake).
function(towsim_git_commit_header dir)
  add_custom_target(towsim_git_commit ALL
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${dir}/towsim/git_commit.hpp
            -P ${CMAKE_SOURCE_DIR}/cmake/write_git_commit.cmake
    BYPRODUCTS ${dir}/towsim/git_commit.hpp
    COMMENT "Recording the git commit"
    VERBATIM)
endfunction()
