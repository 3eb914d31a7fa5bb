# One Catch2 executable; each TEST_CASE becomes a ctest test. Tests tagged [long] are hidden from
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
