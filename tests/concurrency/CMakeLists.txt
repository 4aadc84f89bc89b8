# Ipopt's users from several threads at once (constrained IK, analyses, motion solves). Also built
# and run under ThreadSanitizer by scripts/test.sh (build-tsan).
dockplan_test(concurrency_test
  SOURCES ipopt_concurrency_test.cpp mumps_call_monitor.cpp
  DEPENDS dockplan::planner ${CMAKE_DL_LIBS}
  LABELS concurrency)
