# Fuzz targets for every file parser and DDS sample check (tests/fuzz/fuzz_targets.hpp).
#
# In the suite (DOCKPLAN_BUILD_TESTS): fuzz_corpus_test runs every file of
# tests/fuzz/corpus/<target>/ through its target, so the seeds and every input that once crashed
# stay answered. With DOCKPLAN_BUILD_FUZZ (clang; scripts/fuzz.sh, in build-asan/ beside the
# sanitized unit suites): one libFuzzer executable fuzz_<target> per target, compiled from the
# harness and its own copy of only the sources that target exercises, so that coverage
# instrumentation (-fsanitize=fuzzer-no-link) stays out of the libraries the unit suites run.
set(fuzz_targets urdf joint_limits srdf study scenario analysis_json dds_samples)

if(DOCKPLAN_BUILD_TESTS)
  set(harnesses)
  foreach(target ${fuzz_targets})
    list(APPEND harnesses fuzz_${target}.cpp)
  endforeach()
  dockplan_test(fuzz_corpus_test
    SOURCES corpus_replay_test.cpp ${harnesses}
    DEPENDS dockplan::hardware dockplan::transport
    LABELS unit)
  # The harnesses use module-private headers (collision/clearance_body.hpp), as the modules do.
  target_include_directories(fuzz_corpus_test PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
endif()
if(NOT DOCKPLAN_BUILD_FUZZ)
  return()
endif()

# Coverage for libFuzzer and the address and undefined-behaviour sanitizers (on already when the
# build has DOCKPLAN_SANITIZE=address,undefined); assertions stay on (Eigen's bounds checks among
# them) whatever the build type.
set(fuzz_flags -fsanitize=fuzzer-no-link -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -UNDEBUG -fno-omit-frame-pointer)
set(kinematics
  solver/src/kinematics/approach_geometry.cpp solver/src/kinematics/joint.cpp
  solver/src/kinematics/joint_distance.cpp solver/src/kinematics/joint_limits_yaml.cpp
  solver/src/kinematics/kinematic_chain.cpp solver/src/kinematics/reach.cpp
  solver/src/kinematics/urdf_chain_loader.cpp solver/src/kinematics/urdf_xml_error.cpp)
set(collision
  solver/src/collision/clearance_model.cpp solver/src/collision/clearance_model_load.cpp
  solver/src/collision/clearance_srdf.cpp solver/src/collision/clearance_mesh.cpp)
set(kinematics_libs PkgConfig::URDFDOM yaml-cpp Eigen3::Eigen fmt::fmt tinyxml2::tinyxml2)
set(fuzz_includes
  ${PROJECT_SOURCE_DIR}/solver/include ${PROJECT_SOURCE_DIR}/solver/src
  ${PROJECT_SOURCE_DIR}/planner/include ${PROJECT_SOURCE_DIR}/planner/src
  ${PROJECT_SOURCE_DIR}/transport/include ${PROJECT_SOURCE_DIR}/hardware/include
  ${PROJECT_SOURCE_DIR}/hardware/src)
# The chain, compiled once for the targets that load one.
list(TRANSFORM kinematics PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(fuzz_kinematics OBJECT ${kinematics})
target_compile_options(fuzz_kinematics PRIVATE ${fuzz_flags})
target_include_directories(fuzz_kinematics PRIVATE ${fuzz_includes})
target_link_libraries(fuzz_kinematics PRIVATE ${kinematics_libs})

# dockplan_fuzz_target(NAME SOURCES <project sources> LIBS <libraries>)
function(dockplan_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(sources)
  foreach(source ${ARG_SOURCES})
    list(APPEND sources ${PROJECT_SOURCE_DIR}/${source})
  endforeach()
  add_executable(fuzz_${name} libfuzzer_entry.cpp fuzz_${name}.cpp ${sources})
  target_compile_definitions(fuzz_${name} PRIVATE DOCKPLAN_FUZZ_TARGET=${name}
                             DOCKPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(fuzz_${name} PRIVATE ${fuzz_includes})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_compile_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer -fsanitize=address,undefined)
endfunction()

dockplan_fuzz_target(urdf SOURCES ${collision} LIBS fuzz_kinematics ${kinematics_libs} fcl assimp::assimp)
dockplan_fuzz_target(joint_limits SOURCES solver/src/kinematics/joint_limits_yaml.cpp LIBS yaml-cpp)
dockplan_fuzz_target(srdf SOURCES solver/src/collision/clearance_srdf.cpp LIBS tinyxml2::tinyxml2 Eigen3::Eigen)
dockplan_fuzz_target(study SOURCES planner/src/study.cpp LIBS fuzz_kinematics ${kinematics_libs})
dockplan_fuzz_target(scenario SOURCES hardware/src/scenario.cpp LIBS yaml-cpp Eigen3::Eigen fmt::fmt)
dockplan_fuzz_target(analysis_json
  SOURCES planner/src/study.cpp planner/src/analysis_json_reader.cpp
  LIBS fuzz_kinematics ${kinematics_libs} nlohmann_json::nlohmann_json)
dockplan_fuzz_target(dds_samples
  SOURCES planner/src/docking/vehicle_state.cpp planner/src/plan_lookup.cpp
          transport/src/docking_conversions.cpp transport/src/plan_conversions.cpp transport/src/stamp.cpp
          hardware/src/command_gate.cpp
  LIBS fuzz_kinematics ${kinematics_libs} dockplan::idl fastrtps fastcdr nlohmann_json::nlohmann_json)

add_custom_target(fuzz_targets)
foreach(target ${fuzz_targets})
  add_dependencies(fuzz_targets fuzz_${target})
endforeach()
