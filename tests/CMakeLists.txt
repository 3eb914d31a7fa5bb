# One Catch2 executable; each TEST_CASE becomes a ctest test. Tests tagged [.long] are hidden from
# the default run and carry the ctest label "long".
file(GLOB TOWSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(towsim_tests ${TOWSIM_TEST_SOURCES})
target_link_libraries(towsim_tests PRIVATE towsim_core Catch2::Catch2)
target_compile_definitions(towsim_tests PRIVATE
  TOWSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs" TOWSIM_BINARY="$<TARGET_FILE:towsim>"
  TOWSIM_FUZZ_DIR="${CMAKE_SOURCE_DIR}/fuzz")
target_include_directories(towsim_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)  # fuzz_input.hpp (test_fuzz_regressions.cpp)
add_dependencies(towsim_tests towsim)
if(TOWSIM_MPI)
  add_dependencies(towsim_tests towsim-mpi)
  target_compile_definitions(towsim_tests PRIVATE TOWSIM_MPI_BINARY="$<TARGET_FILE:towsim-mpi>"
                                                  TOWSIM_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
include(Catch)
# --warn NoTests: a ctest entry whose name does not select its test case (a ';' in a name is a CMake list
# separator and cut it short) fails instead of passing with "No tests ran".
catch_discover_tests(towsim_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} EXTRA_ARGS --warn NoTests)

# Python tests, run by Debian's python3 (TOWSIM_PYTHON) with the apt packages.
function(towsim_python_test name script)
  add_test(NAME "${name}" COMMAND ${CMAKE_COMMAND} -E env MPLBACKEND=Agg
           ${TOWSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/${script} ${ARGN})
  set_tests_properties("${name}" PROPERTIES TIMEOUT 300)
endfunction()
set(TOWSIM_PY_WORK ${CMAKE_BINARY_DIR}/python-tests)
file(MAKE_DIRECTORY ${TOWSIM_PY_WORK})
towsim_python_test("python: study and run files open in xarray and h5py" test_xarray_layout.py
                   $<TARGET_FILE:towsim> ${CMAKE_SOURCE_DIR}/configs ${TOWSIM_PY_WORK})
towsim_python_test("python: docs cite sources and point at nothing outside the repository" test_doc_paths.py
                   ${CMAKE_SOURCE_DIR})
# Not under the sanitizers: Debian's python3 is not built with ASan, and with libasan preloaded the first
# C++ exception that crosses the module fails ASan's own __cxa_throw interceptor check (a CHECK inside
# libsanitizer, before any towsim code runs). The module's C++ is the library the other tests exercise.
if(TOWSIM_PYTHON_PACKAGE AND NOT TOWSIM_SANITIZE)
  add_test(NAME "python: the towsim package runs, trims and studies as the command line does"
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   ${TOWSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_package.py
                   $<TARGET_FILE:towsim> ${CMAKE_SOURCE_DIR}/configs ${TOWSIM_PY_WORK})
  set_tests_properties("python: the towsim package runs, trims and studies as the command line does"
                       PROPERTIES TIMEOUT 300)
endif()
towsim_python_test("python: heat maps and run panels label units, reductions, failures and the turn" test_plots.py
                   ${CMAKE_SOURCE_DIR})
towsim_python_test("python: trials_consistency names the pairs of cases no variant can meet together" test_trials_consistency.py
                   ${CMAKE_SOURCE_DIR} ${TOWSIM_PY_WORK})
towsim_python_test("python: resistance_consistency sums the B-series thrust at the blade area ratio it is given"
                   test_resistance_consistency.py ${CMAKE_SOURCE_DIR})
towsim_python_test("python: towsim figures draws Fig. 2, Fig. 3, the trials comparison and the uncertainty bands; a missing channel is named"
                   test_figures.py $<TARGET_FILE:towsim> ${CMAKE_SOURCE_DIR} ${TOWSIM_PY_WORK})
add_test(NAME "scripts/trials-consistency.sh: every variant is a valid configuration of the trials study"
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/trials-consistency.sh --check ${CMAKE_BINARY_DIR})
# Hidden [.long] test cases (not discovered above) run as one ctest test with the label "long":
# ctest --preset release -L long (the release preset excludes the label).
add_test(NAME long-tests COMMAND towsim_tests "[long]")
set_tests_properties(long-tests PROPERTIES LABELS long WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
