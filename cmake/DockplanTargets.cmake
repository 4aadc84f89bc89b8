# Compile options for the project's own targets: warnings on, and fatal.
function(dockplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Werror)
endfunction()

# dockplan_module(NAME [SOURCES ...] DEPENDS ... PRIVATE_DEPENDS ...): the library of one module,
# with its public headers under <module>/include/dockplan/<module>/[<area>/] and its sources:
# every <module>/src/[<area>/]*.cpp, plus any generated SOURCES. Private headers are included from
# <module>/src/ by their area-qualified path ("ik/docking_residual.hpp").
function(dockplan_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  file(GLOB_RECURSE module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(dockplan_${name} ${module_sources} ${ARG_SOURCES})
  add_library(dockplan::${name} ALIAS dockplan_${name})
  target_include_directories(dockplan_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(dockplan_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  dockplan_warnings(dockplan_${name})
endfunction()

# dockplan_test(NAME SOURCES ... DEPENDS ... [LABELS label]): one GoogleTest executable, registered
# with CTest test by test.
function(dockplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE DOCKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dockplan_warnings(${name})
  include(GoogleTest)
  # gtest_discover_tests writes PROPERTIES unquoted into its script, so a second label would be
  # read as a property name: one label per suite.
  list(LENGTH ARG_LABELS label_count)
  if(label_count GREATER 1)
    message(FATAL_ERROR "dockplan_test(${name}): one label only, got '${ARG_LABELS}'")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# dockplan_benchmark(NAME SOURCES ... DEPENDS ...): a Google Benchmark program, and a CTest smoke
# test that runs each benchmark once, briefly, so they keep working (it measures nothing).
function(dockplan_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE DOCKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dockplan_warnings(${name})
  if(DOCKPLAN_BUILD_TESTS)
    add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.001)
    # A case that reports an error (SkipWithError: it would not measure what it is named for)
    # fails the smoke test; Google Benchmark itself still exits 0.
    set_tests_properties(${name}.smoke PROPERTIES LABELS "benchmark-smoke"
                         FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  endif()
endfunction()
