dockplan_test(docking_unit_test
  SOURCES
    vehicle_state_test.cpp
    vehicle_estimator_test.cpp
    path_prediction_test.cpp
    docking_phase_test.cpp
  DEPENDS dockplan::planner
  LABELS unit)

dockplan_test(docking_loop_test
  SOURCES docking_loop_test.cpp
  DEPENDS dockplan::planner
  LABELS integration)

# Replaces the global operator new to count allocations: a binary of its own.
dockplan_test(docking_tick_test
  SOURCES docking_tick_test.cpp
  DEPENDS dockplan::planner
  LABELS integration)

dockplan_test(docking_property_test
  SOURCES docking_property_test.cpp
  DEPENDS dockplan::planner rapidcheck
  LABELS property)

# The HITL arm with its collision model on a corner of Q (analyses the lab study, ~seconds).
dockplan_test(docking_branch_test
  SOURCES docking_branch_test.cpp
  DEPENDS dockplan::planner
  LABELS integration)
