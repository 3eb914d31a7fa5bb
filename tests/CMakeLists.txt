# One Catch2 executable; each TEST_CASE becomes a ctest test. Tests tagged [.long] are hidden from
# the default run and carry the ctest label "long".
file(GLOB TOWSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(towsim_tests ${TOWSIM_TEST_SOURCES})
target_link_libraries(towsim_tests PRIVATE towsim_core Catch2::Catch2)
target_compile_definitions(towsim_tests PRIVATE
  TOWSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs" TOWSIM_BINARY="$<TARGET_FILE:towsim>")
add_dependencies(towsim_tests towsim)
if(TOWSIM_MPI)
  add_dependencies(towsim_tests towsim-mpi)
  target_compile_definitions(towsim_tests PRIVATE TOWSIM_MPI_BINARY="$<TARGET_FILE:towsim-mpi>"
                                                  TOWSIM_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
include(Catch)
catch_discover_tests(towsim_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
# Hidden [.long] test cases (not discovered above) run as one ctest test with the label "long":
# ctest --preset release -L long (the release preset excludes the label).
add_test(NAME long-tests COMMAND towsim_tests "[long]")
set_tests_properties(long-tests PROPERTIES LABELS long WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
