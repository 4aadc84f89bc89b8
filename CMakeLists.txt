cmake_minimum_required(VERSION 3.25)
project(dockplan VERSION 0.1.0 LANGUAGES C CXX)

# Release is the default: every figure this project quotes comes from an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Off by default: the main job (scripts/run.sh) builds only the executable; scripts/test.sh turns
# both on.
option(DOCKPLAN_BUILD_TESTS "Build the GoogleTest suites" OFF)
option(DOCKPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
# The libFuzzer targets of tests/fuzz: clang only, in a sanitizer build (scripts/fuzz.sh and
# scripts/test.sh share build-asan/, clang with address,undefined, for these and the unit suites).
option(DOCKPLAN_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(DOCKPLAN_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DOCKPLAN_BUILD_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# Sanitizers for every target of this build, as -fsanitize= takes them ("thread",
# "address,undefined") [empty: none]. A sanitizer build gets its own build folder (scripts/test.sh
# uses build-tsan and build-asan); third-party libraries stay uninstrumented.
set(DOCKPLAN_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize= (thread; address,undefined)")
if(DOCKPLAN_SANITIZE)
  # -g1: line numbers in reports at a fraction of -g's compile time.
  add_compile_options(-fsanitize=${DOCKPLAN_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${DOCKPLAN_SANITIZE})
  if(DOCKPLAN_SANITIZE MATCHES "undefined")
    # Undefined behaviour fails the test that hit it instead of printing and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DockplanDependencies)
include(DockplanTargets)

add_subdirectory(solver)
add_subdirectory(planner)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(hardware)
add_subdirectory(apps)

if(DOCKPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOCKPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# With the tests on, tests/ adds tests/fuzz itself.
if(DOCKPLAN_BUILD_FUZZ AND NOT DOCKPLAN_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
