#pragma once
// One movable joint of a serial chain, with its limits.

#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace dockplan::solver {

/// Joint kinds a chain can move. URDF fixed joints are folded into the neighbouring transforms;
/// floating and planar joints are rejected at load time.
enum class JointType { kRevolute, kContinuous, kPrismatic };

/// "revolute", "continuous" or "prismatic", as URDF spells them.
std::string_view to_string(JointType type);

/// Limits of one joint. Positions in rad (m for prismatic), velocities in rad/s (m/s),
/// accelerations in rad/s² (m/s²). A continuous joint has lower = -inf and upper = +inf.
/// Invariants, checked when a chain is loaded: lower <= upper, velocity > 0, acceleration > 0.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

/// A movable joint. X_PJ is the pose of the joint frame J in frame P, the child frame of the
/// previous movable joint (the chain's root link for the first one), with every fixed joint in
/// between folded in. axis is a unit vector in J; the joint rotates about (or slides along) it.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  JointLimits limits;

  bool is_prismatic() const { return type == JointType::kPrismatic; }
  /// True when q lies within [lower, upper] (always for continuous joints, unless q is NaN).
  bool within_position_limits(double q) const { return q >= limits.lower && q <= limits.upper; }
};

}  // namespace dockplan::solver
