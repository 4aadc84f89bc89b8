# The plan lookup (no DDS) and the DDS service with real loopback participants (LABELS dds).
dockplan_test(plan_lookup_test
  SOURCES plan_lookup_test.cpp
  DEPENDS dockplan::planner
  LABELS planner)

dockplan_test(plan_service_test
  SOURCES plan_service_test.cpp plan_conversions_test.cpp on_demand_service_test.cpp
  DEPENDS dockplan::transport
  LABELS dds)

# Two processes: spawns the built `dockplan` (serve, plan, plan-bench).
dockplan_test(serve_process_test
  SOURCES serve_process_test.cpp
  DEPENDS dockplan::transport nlohmann_json::nlohmann_json
  LABELS dds)
target_compile_definitions(serve_process_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(serve_process_test dockplan)

# Docking messages <-> the controller's types (no participant).
dockplan_test(docking_conversions_test
  SOURCES docking_conversions_test.cpp
  DEPENDS dockplan::transport
  LABELS transport)

# The topics' QoS as Fast DDS gets it (no participant).
dockplan_test(topic_qos_test
  SOURCES topic_qos_test.cpp
  DEPENDS dockplan::transport
  LABELS transport)

# The docking controller over DDS: spawns `dockplan serve` and `dockplan vehicle`.
dockplan_test(docking_process_test
  SOURCES docking_process_test.cpp
  DEPENDS dockplan::transport
  LABELS dds)
target_compile_definitions(docking_process_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(docking_process_test dockplan)
