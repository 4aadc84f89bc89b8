#pragma once
// MoveIt-style joint_limits.yaml: per-joint acceleration (and optionally velocity) limits.

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace dockplan::solver {

/// The limits one joint's entry under `joint_limits:` gives. A limit is present when its
/// `has_*_limits` flag is true and its `max_*` value is given.
struct YamlJointLimits {
  std::optional<double> max_velocity;      ///< rad/s (m/s); overrides the URDF's when present
  std::optional<double> max_acceleration;  ///< rad/s² (m/s²)
};

/// Reads `joint_limits: {<joint>: {has_velocity_limits, max_velocity, has_acceleration_limits,
/// max_acceleration}}`. Throws ModelError naming the file and key for a missing file, malformed
/// YAML, a non-numeric or non-positive limit, or a `max_*` without its `has_*` flag set.
std::map<std::string, YamlJointLimits> read_joint_limits_yaml(const std::filesystem::path& path);

/// Where a URDF's limits file is looked for: `<stem>.joint_limits.yaml` beside it, then
/// `joint_limits.yaml` in the same folder. Returns the first that exists, or nothing.
std::optional<std::filesystem::path> find_joint_limits_yaml(const std::filesystem::path& urdf);

}  // namespace dockplan::solver
