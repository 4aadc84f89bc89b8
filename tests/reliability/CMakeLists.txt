# Faults survived: spawns `dockplan serve`, `dockplan bridge` and `dockplan vehicle`, kills them
# with SIGKILL mid-servoing, and misbehaves as a vehicle's navigation.
dockplan_test(fault_test
  SOURCES fault_test.cpp
  DEPENDS dockplan::transport dockplan::hardware
  LABELS dds)
target_include_directories(fault_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/transport ${PROJECT_SOURCE_DIR}/apps)
target_compile_definitions(fault_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(fault_test dockplan)
