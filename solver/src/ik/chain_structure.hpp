#pragma once
// What the docking conditions cannot see in a chain and the generic solvers trip on: joints that
// move neither the TCP nor what the mode constrains of its frame (in axis mode a wrist roll about
// the TCP x axis with the TCP on it), and planar arms, whose joints keep TCP and x axis in one
// plane that only one joint (the turning joint: a yaw, perhaps on a rail along its own axis)
// turns. A planar arm docks a path only when the path lies in one of those planes, and there the
// docking conditions are rank-deficient.

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver::internal {

struct ChainStructure {
  std::vector<int> free_joints;  // joints the conditions of the mode do not depend on
  bool planar = false;
  int turning_joint = -1;        // planar: the joint that turns the plane
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // planar: a point of its axis, root frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // planar: its axis, root frame
  int plane_joint = -1;          // planar: a joint whose axis is the plane's normal a
  double offset_m = 0.0;         // planar: (p_TCP - axis_point)·a, the plane's signed offset, m

  /// Judged at every configuration of samples (a structural property holds at all of them).
  static ChainStructure Of(const KinematicChain& chain, OrientationMode mode,
                           std::span<const JointVector> samples);

  /// Planar arm: the distance of the path line from the nearest plane the turning joint can turn
  /// the arm's plane to, m; 0 when the path is parallel to its axis (every turn of the plane
  /// contains such a direction). NaN when not planar.
  double plane_distance(const ApproachPath& path) const;

  /// Planar arm, path not parallel to the axis: the unit normal of the planes that can hold the
  /// path (either sign). Nothing otherwise (every turn of the plane holds a direction along the axis).
  std::optional<Eigen::Vector3d> path_plane_normal(const ApproachPath& path) const;

  /// Planar arm: turns the turning joint of q so that the arm's plane is the one nearest the path
  /// (of the two through the axis when the plane passes through it, the nearer turn, unless only
  /// the other one lies within the joint's limits).
  void align(const KinematicChain& chain, const ApproachPath& path, JointVector* q) const;
};

}  // namespace dockplan::solver::internal
