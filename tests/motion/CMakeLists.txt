dockplan_test(motion_test
  SOURCES
    synchronized_profile_test.cpp
    time_optimal_motion_test.cpp
    interception_test.cpp
    motion_input_test.cpp
    preparation_motion_test.cpp
    online_step_test.cpp
  DEPENDS dockplan::solver
  LABELS motion)
