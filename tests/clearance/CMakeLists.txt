dockplan_test(clearance_test
  SOURCES
    clearance_geometry_test.cpp
    clearance_gradient_test.cpp
    allowed_collisions_test.cpp
    mesh_clearance_test.cpp
  DEPENDS dockplan::solver
  LABELS solver)
