# planner: studies, dockability analysis, regions, optimal approach path, result files, figures,
# the analysis cache. Never includes a DDS header.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of model files and cache keys
dockplan_module(planner
  DEPENDS
    dockplan::solver
    nlohmann_json::nlohmann_json
    fmt::fmt  # docking_controller.hpp formats into its fixed buffers
  PRIVATE_DEPENDS
    CGAL::CGAL
    Boost::headers  # Boost.Random's Sobol sequence (design sweeps)
    tinyxml2::tinyxml2  # candidate URDFs of design sweeps
    yaml-cpp
    OpenSSL::Crypto
    Threads::Threads)
