#pragma once
// MoveIt's joint_limits.yaml: per-joint position, velocity and acceleration limits that override
// the URDF's, read as MoveIt reads them.

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace dockplan::solver {

/// One limit value as the file gives it. degrees is true when the value carried the YAML tag
/// `!degrees` (deg, deg/s, deg/s²): the chain loader converts it for a revolute or continuous joint
/// and refuses it for a prismatic one.
struct YamlLimit {
  double value = 0.0;
  bool degrees = false;
};

/// The limits one joint's entry gives. As in MoveIt, a `max_*` (or `min_position`/`max_position`)
/// value counts only when its `has_*_limits` flag is true; with the flag false or absent the value
/// is ignored, whatever it is (the Setup Assistant writes `has_acceleration_limits: false,
/// max_acceleration: 0`). Present limits override the URDF's.
struct YamlJointLimits {
  std::optional<YamlLimit> min_position;      ///< rad (m)
  std::optional<YamlLimit> max_position;      ///< rad (m)
  std::optional<YamlLimit> max_velocity;      ///< rad/s (m/s), > 0
  std::optional<YamlLimit> max_acceleration;  ///< rad/s² (m/s²), > 0
};

/// Reads the `joint_limits:` map of a MoveIt limits file: at the top level (MoveIt 1, MoveIt 2's
/// config package) or in a ROS 2 parameter file (`<node or /**>: ros__parameters:
/// [robot_description_planning:] joint_limits:`). Other keys (default_velocity_scaling_factor,
/// cartesian_limits, has_jerk_limits, ...) are ignored. Values may carry `!degrees`; any other
/// application tag is refused. Throws ModelError naming the file and key for a missing file,
/// malformed YAML, no joint_limits map, a flag that is not a boolean, a flagged limit that is
/// missing, not a number, not finite, or not > 0 (velocity, acceleration), min_position above
/// max_position, and an unknown tag.
std::map<std::string, YamlJointLimits> read_joint_limits_yaml(const std::filesystem::path& path);

/// Where a URDF's limits file is looked for: `<stem>.joint_limits.yaml` beside it, then
/// `joint_limits.yaml` in the same folder. Returns the first that exists, or nothing.
std::optional<std::filesystem::path> find_joint_limits_yaml(const std::filesystem::path& urdf);

}  // namespace dockplan::solver
