dockplan_test(solver_ik_test
  SOURCES docking_pose_test.cpp
  DEPENDS dockplan::solver
  LABELS solver)
