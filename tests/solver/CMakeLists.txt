dockplan_test(solver_kinematics_test
  SOURCES
    kinematic_chain_test.cpp
    urdf_errors_test.cpp
    approach_geometry_test.cpp
    joint_distance_test.cpp
  DEPENDS dockplan::solver Ceres::ceres
  LABELS solver)
