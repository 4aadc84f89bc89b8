#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dockplan/solver/kinematics/model_error.hpp"

namespace dockplan::solver {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw ModelError(path.string() + ": " + what);
}

// The tag of a scalar: yaml-cpp reports "?" for a plain scalar, "!" for a quoted one, the full
// URI for a standard tag (!!float) and the tag as written for an application tag (!degrees).
bool is_degrees(const std::filesystem::path& path, const std::string& key, const YAML::Node& node) {
  const std::string& tag = node.Tag();
  if (tag.empty() || tag == "?" || tag == "!" || tag == "tag:yaml.org,2002:float" ||
      tag == "tag:yaml.org,2002:int") {
    return false;
  }
  if (tag == "!degrees") return true;
  fail(path, key + ": tag '" + tag + "' is not understood (only !degrees is; plain values are SI)");
}

YamlLimit number(const std::filesystem::path& path, const std::string& key, const YAML::Node& node) {
  if (!node.IsScalar()) fail(path, key + " must be a number");
  YamlLimit limit;
  limit.degrees = is_degrees(path, key, node);
  try {
    limit.value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, key + " must be a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(limit.value)) fail(path, key + " must be finite, got " + node.Scalar());
  return limit;
}

// MoveIt: a `has_*_limits` flag that is true makes its values count; false or absent, they are
// ignored.
bool flag(const std::filesystem::path& path, const std::string& where, const YAML::Node& entry,
          const std::string& flag_key) {
  const YAML::Node node = entry[flag_key];
  if (!node) return false;
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(path, where + flag_key + " must be true or false, got '" + (node.IsScalar() ? node.Scalar() : "a map or list") + "'");
  }
}

std::optional<YamlLimit> flagged(const std::filesystem::path& path, const std::string& where,
                                 const YAML::Node& entry, bool on, const std::string& flag_key,
                                 const std::string& value_key, bool positive) {
  if (!on) return std::nullopt;
  const YAML::Node node = entry[value_key];
  if (!node) fail(path, where + flag_key + " is true but " + value_key + " is missing");
  YamlLimit limit = number(path, where + value_key, node);
  if (positive && !(limit.value > 0.0)) {
    fail(path, where + value_key + " must be > 0, got " + node.Scalar());
  }
  return limit;
}

// node[a.b.c], where a ROS 2 parameter file may nest the parts or join some of them with dots;
// an undefined node (false) when it is not there (a default YAML::Node is a defined null).
YAML::Node descend(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t first = 0) {
  if (first == parts.size()) return node;
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  std::string key;
  for (std::size_t k = first; k < parts.size(); ++k) {
    key += (k == first ? "" : ".") + parts[k];
    if (const YAML::Node child = node[key]) {
      if (YAML::Node found = descend(child, parts, k + 1)) return found;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node find_limits(const std::filesystem::path& path, const YAML::Node& root) {
  if (!root.IsMap()) fail(path, "no 'joint_limits:' map (the file is not a YAML map)");
  if (const YAML::Node top = root["joint_limits"]) return top;
  std::vector<std::pair<std::string, YAML::Node>> found;
  for (const auto& item : root) {
    const YAML::Node params = descend(item.second, {"ros__parameters"});
    if (!params) continue;
    YAML::Node limits = descend(params, {"robot_description_planning", "joint_limits"});
    if (!limits) limits = descend(params, {"joint_limits"});
    if (limits) found.emplace_back(item.first.IsScalar() ? item.first.Scalar() : "?", limits);
  }
  if (found.empty()) {
    fail(path, "no 'joint_limits:' map (looked at the top level and under <node>: ros__parameters: "
               "[robot_description_planning:])");
  }
  if (found.size() > 1) {
    fail(path, "joint_limits under several nodes ('" + found[0].first + "', '" + found[1].first +
                   "'): keep one");
  }
  return found.front().second;
}

}  // namespace

std::map<std::string, YamlJointLimits> read_joint_limits_yaml(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) fail(path, "no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    fail(path, "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const YAML::Node limits = find_limits(path, root);
  if (!limits.IsMap()) fail(path, "joint_limits must be a map of joint names");
  std::map<std::string, YamlJointLimits> result;
  for (const auto& item : limits) {
    if (!item.first.IsScalar()) {
      fail(path, "joint_limits: a key at line " + std::to_string(item.first.Mark().line + 1) + " is not a joint name");
    }
    const std::string joint = item.first.Scalar();
    const std::string where = "joint_limits." + joint + ".";
    const YAML::Node& entry = item.second;
    if (!entry.IsMap()) fail(path, "joint_limits." + joint + " must be a map");
    YamlJointLimits l;
    const bool position = flag(path, where, entry, "has_position_limits");
    l.min_position = flagged(path, where, entry, position, "has_position_limits", "min_position", false);
    l.max_position = flagged(path, where, entry, position, "has_position_limits", "max_position", false);
    if (l.min_position && l.min_position->degrees != l.max_position->degrees) {
      fail(path, where + "min_position and max_position must both carry !degrees or neither");
    }
    if (l.min_position && !(l.min_position->value < l.max_position->value)) {
      fail(path, where + "min_position " + entry["min_position"].Scalar() + " must be below max_position " +
                     entry["max_position"].Scalar());
    }
    l.max_velocity = flagged(path, where, entry, flag(path, where, entry, "has_velocity_limits"),
                             "has_velocity_limits", "max_velocity", true);
    l.max_acceleration = flagged(path, where, entry, flag(path, where, entry, "has_acceleration_limits"),
                                 "has_acceleration_limits", "max_acceleration", true);
    result[joint] = l;
  }
  return result;
}

std::optional<std::filesystem::path> find_joint_limits_yaml(const std::filesystem::path& urdf) {
  const std::filesystem::path folder = urdf.parent_path();
  for (const std::filesystem::path& candidate :
       {folder / (urdf.stem().string() + ".joint_limits.yaml"), folder / "joint_limits.yaml"}) {
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  }
  return std::nullopt;
}

}  // namespace dockplan::solver
