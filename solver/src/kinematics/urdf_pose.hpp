#pragma once
// urdfdom's pose (position + quaternion) as an Eigen isometry: the one conversion every reader of
// URDF origins in solver/ uses.

#include <Eigen/Geometry>
#include <urdf_model/pose.h>

namespace dockplan::solver::internal {

inline Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

}  // namespace dockplan::solver::internal
