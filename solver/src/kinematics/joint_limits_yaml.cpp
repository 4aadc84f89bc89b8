#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"

#include <cmath>
#include <string>

#include <yaml-cpp/yaml.h>

#include "dockplan/solver/kinematics/model_error.hpp"

namespace dockplan::solver {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw ModelError(path.string() + ": " + what);
}

// One `max_*` limit, present only when its `has_*` flag is true.
std::optional<double> read_limit(const std::filesystem::path& path, const std::string& joint,
                                 const YAML::Node& entry, const std::string& kind) {
  const std::string flag_key = "has_" + kind + "_limits";
  const std::string value_key = "max_" + kind;
  const std::string where = "joint_limits." + joint + ".";
  bool flag = false;
  if (const YAML::Node flag_node = entry[flag_key]) {
    try {
      flag = flag_node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(path, where + flag_key + " must be true or false, got '" + flag_node.Scalar() + "'");
    }
  }
  const YAML::Node value_node = entry[value_key];
  if (!flag) {
    if (value_node) fail(path, where + value_key + " is given but " + flag_key + " is not true");
    return std::nullopt;
  }
  if (!value_node) fail(path, where + flag_key + " is true but " + value_key + " is missing");
  double value = 0.0;
  try {
    value = value_node.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, where + value_key + " must be a number, got '" + value_node.Scalar() + "'");
  }
  if (!std::isfinite(value) || value <= 0.0) {
    fail(path, where + value_key + " must be finite and > 0, got " + value_node.Scalar());
  }
  return value;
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
  // Subscripting a scalar or a list throws yaml-cpp's own error: look only into a mapping.
  const YAML::Node limits = root.IsMap() ? root["joint_limits"] : YAML::Node();
  if (!limits || !limits.IsMap()) fail(path, "no 'joint_limits:' map");
  std::map<std::string, YamlJointLimits> result;
  for (const auto& item : limits) {
    if (!item.first.IsScalar()) {
      fail(path, "joint_limits: a key at line " + std::to_string(item.first.Mark().line + 1) + " is not a joint name");
    }
    const std::string joint = item.first.Scalar();
    if (!item.second.IsMap()) fail(path, "joint_limits." + joint + " must be a map");
    result[joint] = {read_limit(path, joint, item.second, "velocity"),
                     read_limit(path, joint, item.second, "acceleration")};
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
