dockplan_test(solver_ik_test
  SOURCES docking_pose_test.cpp
  DEPENDS dockplan::solver
  LABELS solver)
# Its own binary: it replaces the global operator new to count allocations.
dockplan_test(solver_fast_ik_allocation_test
  SOURCES fast_ik_allocation_test.cpp
  DEPENDS dockplan::solver
  LABELS solver)
dockplan_test(solver_planar_arm_test
  SOURCES planar_arm_test.cpp
  DEPENDS dockplan::solver
  LABELS solver)
