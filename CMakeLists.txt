cmake_minimum_required(VERSION 3.25)
project(mtpsim VERSION 0.1.0 DESCRIPTION "Motion-to-photon latency simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MTPSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(MTPSIM_BUILD_BENCH "Build the benchmark executables" ON)
option(MTPSIM_CHECKED "Overflow checks on time arithmetic (on in Debug by default)" OFF)
option(MTPSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MTPSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; libraries instrumented)" OFF)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

if(MTPSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MTPSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MTPSIM_FUZZ needs clang (libFuzzer): configure with --preset fuzz")
  endif()
  # Coverage instrumentation and sanitizers on everything of ours; fuzz/ links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependency graph: tracking, render and display stand on sim's core only;
# sim/pipeline, sim/config and sim/app (and the mtpsim executable) stand on all.
add_subdirectory(sim/core)
add_subdirectory(tracking)
add_subdirectory(render)
add_subdirectory(display)
add_subdirectory(sim/metrics)
add_subdirectory(sim)  # pipeline, config, app

if(MTPSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MTPSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MTPSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
