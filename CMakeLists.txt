cmake_minimum_required(VERSION 3.25)
project(towsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)  # installed programs find Debian's serial HDF5 as the built ones do
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOWSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TOWSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package; scripts/install-deps.sh installs them all.
macro(towsim_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "towsim needs ${pkg}: install the Debian package '${debian}' "
                        "(or run 'sudo bash scripts/install-deps.sh').")
  endif()
endmacro()
towsim_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
towsim_require(yaml-cpp libyaml-cpp-dev)
option(TOWSIM_FUZZ "Build only the libFuzzer target for the loaders (clang; preset 'fuzz')" OFF)
if(TOWSIM_FUZZ)  # the loaders need Eigen and yaml-cpp only
  set(TOWSIM_MPI OFF CACHE BOOL "" FORCE)
else()
  towsim_require(CLI11 libcli11-dev)
  towsim_require(TBB libtbb-dev)
  towsim_require(Catch2 catch2)
  towsim_require(NLopt libnlopt-dev)
endif()
option(TOWSIM_MPI "Build towsim-mpi, the MPI master/worker study executor (OpenMPI)" ON)
if(TOWSIM_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "TOWSIM_MPI needs MPI: install the Debian packages 'libopenmpi-dev openmpi-bin' "
                        "(or configure with -DTOWSIM_MPI=OFF).")
  endif()
endif()
# The C and high-level C APIs only: libhdf5_cpp creates 125 HDF5 objects at load time (its predefined
# types), which towsim does not use and which spoil the open-object counts of the I/O tests.
find_package(HDF5 COMPONENTS C HL QUIET)
if(NOT HDF5_FOUND AND NOT TOWSIM_FUZZ)
  message(FATAL_ERROR "towsim needs HDF5: install the Debian package 'libhdf5-dev'.")
endif()

# Debian's own python3 (not a python3 that comes first on PATH: only /usr/bin/python3 imports the apt
# packages) runs `towsim plot`, the heat maps and the Python tests.
if(NOT TOWSIM_FUZZ)
  find_program(TOWSIM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT TOWSIM_PYTHON)
    message(FATAL_ERROR "towsim needs Debian's /usr/bin/python3: install the Debian package 'python3'.")
  endif()
  set(TOWSIM_PYTHON_MODULES xarray h5netcdf h5py numpy matplotlib pandas)
  set(TOWSIM_PYTHON_MISSING "")
  foreach(module IN LISTS TOWSIM_PYTHON_MODULES)
    execute_process(COMMAND ${TOWSIM_PYTHON} -c "import ${module}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      list(APPEND TOWSIM_PYTHON_MISSING python3-${module})
    endif()
  endforeach()
  if(TOWSIM_PYTHON_MISSING)
    list(JOIN TOWSIM_PYTHON_MISSING " " missing)
    message(FATAL_ERROR "towsim needs Python modules for ${TOWSIM_PYTHON}: install the Debian packages "
                        "'${missing}' (or run 'sudo bash scripts/install-deps.sh').")
  endif()
endif()

# Program version and git commit, recorded in every output file: the commit is taken at every build
# (towsim/git_commit.hpp, cmake/git_commit.cmake), not at configure time.
include(${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake)

option(TOWSIM_PYTHON_PACKAGE "Build the towsim Python package (pybind11, for Debian's python3)" ON)

enable_testing()
if(TOWSIM_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(engine)
  if(TOWSIM_PYTHON_PACKAGE)
    add_subdirectory(python)
  endif()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()

# `cmake --install build --prefix DIR`: the programs in DIR/bin and the plot scripts in DIR/share/towsim/postprocess,
# where `towsim plot`, `towsim figures` and `towsim envelope --png` look first (then in the source tree).
if(NOT TOWSIM_FUZZ)
  install(TARGETS towsim RUNTIME DESTINATION bin)
  if(TOWSIM_MPI)
    install(TARGETS towsim-mpi RUNTIME DESTINATION bin)
  endif()
  install(FILES postprocess/plot.py postprocess/heatmap.py postprocess/units.py postprocess/preview.py
                postprocess/figures.py postprocess/time_histories.py postprocess/trials_comparison.py
                postprocess/uncertainty_bands.py postprocess/csv_figure.py DESTINATION share/towsim/postprocess)
endif()
