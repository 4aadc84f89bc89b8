# The device seam, the loopback mock and the simulated devices (no DDS).
dockplan_test(device_test
  SOURCES device_lifecycle_test.cpp simulated_arm_test.cpp scenario_sensor_test.cpp
  DEPENDS dockplan::hardware
  LABELS hardware)

# The bridge with real loopback participants; the watchdog test SIGKILLs a setpoint publisher.
add_executable(setpoint_publisher setpoint_publisher.cpp)
target_link_libraries(setpoint_publisher PRIVATE dockplan::transport)
dockplan_warnings(setpoint_publisher)
dockplan_test(bridge_test
  SOURCES bridge_test.cpp
  DEPENDS dockplan::hardware
  LABELS dds)
target_compile_definitions(bridge_test PRIVATE SETPOINT_PUBLISHER="$<TARGET_FILE:setpoint_publisher>")
add_dependencies(bridge_test setpoint_publisher)

# Two processes: spawns the built `dockplan bridge`.
dockplan_test(bridge_process_test
  SOURCES bridge_process_test.cpp
  DEPENDS dockplan::transport
  LABELS dds)
target_compile_definitions(bridge_process_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(bridge_process_test dockplan)

# `dockplan sim` end to end (one process, six loopback participants).
dockplan_test(sim_process_test
  SOURCES sim_process_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS dds)
target_compile_definitions(sim_process_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(sim_process_test dockplan)
