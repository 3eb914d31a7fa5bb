# libFuzzer target for the configuration and study loaders and --set (option TOWSIM_FUZZ, clang only):
#   cmake --preset fuzz && cmake --build --preset fuzz && ctest --preset fuzz     # bounded run (1 min)
#   cmake --build --preset fuzz --target fuzz-long                               # 30 minutes on one core
# The seed corpus is made from configs/ and studies/ (scripts/fuzz-corpus.sh); new inputs go to
# build-fuzz/fuzz-work. A campaign in chunks on one core, niced (docs/fuzzing.md has the results):
#   nice -n 10 build-fuzz/fuzz/towsim_fuzz -dict=fuzz/yaml.dict -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
#     -print_final_stats=1 -jobs=1 -workers=1 -max_total_time=2700 WORK_DIR build-fuzz/fuzz-corpus
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TOWSIM_FUZZ needs clang (Debian 'clang'): configure with the 'fuzz' preset")
endif()
# Every loader (config/, the vehicle's guidance patterns, the study definition) and what they call.
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/towsim/config/*.cpp)
foreach(src model/model.cpp nav/patterns.cpp physics/tow_point.cpp physics/hull_loads.cpp
            physics/lifting_surface.cpp physics/propulsion.cpp study/study_def.cpp study/design.cpp
            study/distribution.cpp study/rng.cpp study/sobol.cpp)
  list(APPEND FUZZ_SOURCES ${CMAKE_SOURCE_DIR}/engine/towsim/${src})
endforeach()
include(${CMAKE_SOURCE_DIR}/cmake/wageningen.cmake)
towsim_wageningen_header(${CMAKE_CURRENT_BINARY_DIR}/generated)
towsim_git_commit_header(${CMAKE_CURRENT_BINARY_DIR}/generated)
add_executable(towsim_fuzz fuzz_loaders.cpp ${FUZZ_SOURCES})
add_dependencies(towsim_fuzz towsim_git_commit)
target_include_directories(towsim_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/engine ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(towsim_fuzz PRIVATE TOWSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
  TOWSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(towsim_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g)
target_link_options(towsim_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(towsim_fuzz PRIVATE Eigen3::Eigen yaml-cpp)

set(FUZZ_CORPUS ${CMAKE_BINARY_DIR}/fuzz-corpus)
add_custom_target(fuzz-corpus
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz-corpus.sh ${CMAKE_SOURCE_DIR} ${FUZZ_CORPUS}
  COMMENT "seed corpus from configs/ and studies/")
add_dependencies(towsim_fuzz fuzz-corpus)
set(FUZZ_FLAGS -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1
    -dict=${CMAKE_SOURCE_DIR}/fuzz/yaml.dict)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz-work)
add_test(NAME "fuzz: config, study and --set loaders (bounded run)"
  COMMAND towsim_fuzz ${FUZZ_FLAGS} -max_total_time=60 -runs=2000000 ${CMAKE_BINARY_DIR}/fuzz-work ${FUZZ_CORPUS})
# The longer run: its final statistics (executions, exec/s) are in build-fuzz/fuzz-0.log.
add_custom_target(fuzz-long
  COMMAND towsim_fuzz ${FUZZ_FLAGS} -max_total_time=1800 -jobs=1 -workers=1 fuzz-work ${FUZZ_CORPUS}
  DEPENDS towsim_fuzz WORKING_DIRECTORY ${CMAKE_BINARY_DIR} USES_TERMINAL)
