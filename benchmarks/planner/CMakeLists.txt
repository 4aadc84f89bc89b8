dockplan_benchmark(planner_bench
  SOURCES analysis_bench.cpp
  DEPENDS dockplan::planner)
