# towsim_core: the engine library (model, physics, coupling, integrators, I/O, studies).
file(GLOB_RECURSE TOWSIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/towsim/*.cpp)
add_library(towsim_core STATIC ${TOWSIM_CORE_SOURCES})

# The Wageningen B-series coefficients, compiled in from the data file (one source of truth).
include(${CMAKE_SOURCE_DIR}/cmake/wageningen.cmake)
towsim_wageningen_header(${CMAKE_CURRENT_BINARY_DIR}/generated)
towsim_git_commit_header(${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(towsim_core towsim_git_commit)
target_include_directories(towsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated
                                              ${HDF5_INCLUDE_DIRS})
target_compile_definitions(towsim_core PUBLIC
  TOWSIM_VERSION="${PROJECT_VERSION}"
  TOWSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ${HDF5_DEFINITIONS})
target_link_libraries(towsim_core PUBLIC Eigen3::Eigen yaml-cpp TBB::tbb NLopt::nlopt
  ${HDF5_HL_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_options(towsim_core PRIVATE -Wall -Wextra)
# The Python module links the library into a shared object.
if(TOWSIM_PYTHON_PACKAGE)
  set_target_properties(towsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_executable(towsim cli/main.cpp cli/common.cpp cli/run_commands.cpp cli/study_commands.cpp cli/definitions.cpp cli/result_commands.cpp
  cli/nav_commands.cpp cli/calibrate_command.cpp cli/uncertainty_command.cpp)
target_compile_definitions(towsim PRIVATE TOWSIM_PYTHON="${TOWSIM_PYTHON}")
target_link_libraries(towsim PRIVATE towsim_core CLI11::CLI11)
set_target_properties(towsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# towsim-mpi: the study engine master/worker across MPI ranks (option TOWSIM_MPI).
if(TOWSIM_MPI)
  add_executable(towsim-mpi mpi/towsim_mpi.cpp)
  target_link_libraries(towsim-mpi PRIVATE towsim_core MPI::MPI_CXX CLI11::CLI11)
  set_target_properties(towsim-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
