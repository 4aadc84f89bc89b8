# The plan lookup (no DDS) and the DDS service with real loopback participants (LABELS dds).
dockplan_test(plan_lookup_test
  SOURCES plan_lookup_test.cpp
  DEPENDS dockplan::planner
  LABELS planner)

dockplan_test(plan_service_test
  SOURCES plan_service_test.cpp plan_conversions_test.cpp
  DEPENDS dockplan::transport
  LABELS dds)
