# solver: kinematics, docking-pose IK, clearance, time-optimal joint motion, planar geometry.
# Never includes a DDS header.
dockplan_module(solver
  DEPENDS
    Eigen3::Eigen
  PRIVATE_DEPENDS
    PkgConfig::URDFDOM
    Ceres::ceres
    dockplan::ipopt
    fcl
    tinyxml2::tinyxml2
    yaml-cpp)
