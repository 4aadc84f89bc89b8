dockplan_test(planner_unit_test
  SOURCES
    study_test.cpp
    dockability_metric_test.cpp
    approach_region_test.cpp
    optimal_approach_path_test.cpp
    analysis_cache_test.cpp
    analysis_files_test.cpp
    cached_analysis_test.cpp
    design_sweep_test.cpp
  DEPENDS dockplan::planner
  LABELS unit)

dockplan_test(dockability_analysis_test
  SOURCES dockability_analysis_test.cpp
  DEPENDS dockplan::planner
  LABELS integration)

dockplan_test(on_demand_planner_test
  SOURCES on_demand_planner_test.cpp
  DEPENDS dockplan::planner
  LABELS integration)
