cmake_minimum_required(VERSION 3.25)
project(towsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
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
towsim_require(CLI11 libcli11-dev)
towsim_require(TBB libtbb-dev)
towsim_require(OpenMP "libgomp1 (part of g++)")
towsim_require(Catch2 catch2)
find_package(HDF5 COMPONENTS C CXX HL QUIET)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "towsim needs HDF5 with its C++ API: install the Debian package 'libhdf5-dev'.")
endif()

# Program version and git commit, recorded in every output file.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE TOWSIM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TOWSIM_GIT_COMMIT)
  set(TOWSIM_GIT_COMMIT "unknown")
endif()

add_subdirectory(engine)
enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
