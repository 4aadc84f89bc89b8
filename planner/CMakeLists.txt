# planner: studies, dockability analysis, regions, optimal approach path, result files, figures.
# Never includes a DDS header.
dockplan_module(planner
  DEPENDS
    dockplan::solver
  PRIVATE_DEPENDS
    CGAL::CGAL
    yaml-cpp
    nlohmann_json::nlohmann_json
    Threads::Threads)
