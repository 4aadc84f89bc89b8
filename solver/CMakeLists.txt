# solver: four areas (docs/design.md "Architecture"): kinematics/, ik/, collision/, motion/.
# Never includes a DDS header.
dockplan_module(solver
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    fmt::fmt
    PkgConfig::URDFDOM
    Ceres::ceres
    dockplan::ipopt
    fcl
    tinyxml2::tinyxml2
    yaml-cpp)
