// KinematicChain::FromUrdfFile: urdfdom parses, this file walks root -> tip and validates.

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "kinematics/urdf_pose.hpp"
#include "kinematics/urdf_xml_error.hpp"

namespace dockplan::solver {
namespace {

// urdfdom reports why a parse failed through console_bridge, on stderr. Collect those lines so the
// error we throw says why, in one line, and nothing else reaches the terminal.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && !text.empty()) {
      if (!joined_.empty()) joined_ += "; ";
      joined_ += text;
    }
  }
  const std::string& text() const { return joined_; }

 private:
  std::string joined_;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

std::string strip_newlines(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

using internal::to_isometry;

class ChainBuilder {
 public:
  ChainBuilder(std::filesystem::path urdf, const ChainOptions& options)
      : urdf_(std::move(urdf)), options_(options) {}

  KinematicChain build() {
    parse();
    const std::string root = options_.root_link.empty() ? model_->getRoot()->name
                                                         : options_.root_link;
    require_link(root, "root");
    const std::string tip = options_.tip_link.empty() ? only_leaf_below(root) : options_.tip_link;
    require_link(tip, "tip");
    const std::vector<urdf::JointConstSharedPtr> path = joints_from(root, tip);
    load_yaml_limits();

    std::vector<Joint> joints;
    std::vector<ChainLink> links{{root, -1, Eigen::Isometry3d::Identity()}};
    Eigen::Isometry3d X_pending = Eigen::Isometry3d::Identity();  // fixed joints since the last one
    for (const urdf::JointConstSharedPtr& uj : path) {
      X_pending = X_pending * to_isometry(uj->parent_to_joint_origin_transform);
      if (uj->type != urdf::Joint::FIXED) {
        joints.push_back(make_joint(*uj, X_pending));
        X_pending = Eigen::Isometry3d::Identity();
      }
      links.push_back({uj->child_link_name, static_cast<int>(joints.size()) - 1, X_pending});
    }
    if (joints.empty()) fail("chain " + root + " -> " + tip + " has no movable joint");
    add_fixed_branches(&links);
    try {
      return KinematicChain(model_->getName(), root, tip, std::move(joints), X_pending,
                            std::move(links), yaml_path_);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError(urdf_.string() + ": " + what);
  }

  void parse() {
    std::ifstream in(urdf_);
    if (!std::filesystem::is_regular_file(urdf_) || !in) fail("no such file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    if (const std::string xml = internal::urdf_xml_error(buffer.str()); !xml.empty()) {
      fail("malformed URDF: " + xml);
    }
    const std::lock_guard<std::mutex> lock(console_mutex());
    CapturedLog log;
    model_ = urdf::parseURDF(buffer.str());
    if (!model_) {
      fail("malformed URDF" + (log.text().empty() ? std::string() : ": " + strip_newlines(log.text())));
    }
  }

  void require_link(const std::string& name, const std::string& role) const {
    if (!model_->getLink(name)) fail("unknown " + role + " link '" + name + "'");
  }

  std::string only_leaf_below(const std::string& root) const {
    std::vector<std::string> leaves;
    std::vector<urdf::LinkConstSharedPtr> stack{model_->getLink(root)};
    while (!stack.empty()) {
      const urdf::LinkConstSharedPtr link = stack.back();
      stack.pop_back();
      if (link->child_links.empty()) leaves.push_back(link->name);
      for (const auto& child : link->child_links) stack.push_back(child);
    }
    if (leaves.size() != 1) {
      std::string names;
      for (const auto& l : leaves) names += (names.empty() ? "" : ", ") + l;
      fail("several leaf links below '" + root + "' (" + names + "): name the tip link (--tip, or tip_link in a study)");
    }
    return leaves.front();
  }

  // Joints from root to tip, in order; fails when the tip is not below the root.
  std::vector<urdf::JointConstSharedPtr> joints_from(const std::string& root,
                                                     const std::string& tip) const {
    std::vector<urdf::JointConstSharedPtr> reversed;
    urdf::LinkConstSharedPtr link = model_->getLink(tip);
    while (link->name != root) {
      if (!link->parent_joint) {
        fail("tip link '" + tip + "' is not below root link '" + root + "'");
      }
      reversed.push_back(link->parent_joint);
      link = model_->getLink(link->parent_joint->parent_link_name);
    }
    if (reversed.empty()) fail("tip link '" + tip + "' is the root link");
    return {reversed.rbegin(), reversed.rend()};
  }

  // Links hanging off the chain by fixed joints only ride along with their chain link.
  void add_fixed_branches(std::vector<ChainLink>* links) const {
    std::set<std::string> on_chain;
    for (const ChainLink& link : *links) on_chain.insert(link.name);
    std::vector<ChainLink> stack(links->begin(), links->end());
    while (!stack.empty()) {
      const ChainLink parent = stack.back();
      stack.pop_back();
      for (const auto& child : model_->getLink(parent.name)->child_joints) {
        if (child->type != urdf::Joint::FIXED || on_chain.count(child->child_link_name)) continue;
        const ChainLink link{child->child_link_name, parent.joint,
                             parent.X_JL * to_isometry(child->parent_to_joint_origin_transform)};
        on_chain.insert(link.name);
        links->push_back(link);
        stack.push_back(link);
      }
    }
  }

  // The limits file overrides the URDF's limits (MoveIt's semantics). Without one, velocities and
  // positions come from the URDF and the chain has no acceleration limits: loading works, and what
  // needs them (motion, the acceleration-aware metric) says so.
  void load_yaml_limits() {
    std::filesystem::path file = options_.joint_limits_yaml;
    if (file.empty()) {
      const auto found = find_joint_limits_yaml(urdf_);
      if (!found) return;
      file = *found;
    }
    yaml_path_ = file;
    yaml_ = read_joint_limits_yaml(file);
  }

  // A limit from the YAML file in SI: !degrees converted for a revolute or continuous joint,
  // refused for a prismatic one (whose limits are in m).
  double si(const urdf::Joint& uj, const YamlLimit& limit, const std::string& key) const {
    if (!limit.degrees) return limit.value;
    if (uj.type == urdf::Joint::PRISMATIC) {
      throw ModelError(yaml_path_.string() + ": joint_limits." + uj.name + "." + key +
                       ": !degrees on prismatic joint '" + uj.name + "' (its limits are in m)");
    }
    return limit.value * std::numbers::pi / 180.0;
  }

  std::string yaml_name() const {
    return yaml_path_.empty() ? "no " + urdf_.stem().string() + ".joint_limits.yaml beside the URDF"
                              : "none in " + yaml_path_.string();
  }

  Joint make_joint(const urdf::Joint& uj, const Eigen::Isometry3d& X_PJ) const {
    const std::string where = "joint '" + uj.name + "': ";
    Joint j;
    j.name = uj.name;
    j.X_PJ = X_PJ;
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      default: fail(where + "unsupported joint type (floating, planar)");
    }
    if (uj.mimic) fail(where + "<mimic> joints are not supported on the chain");
    const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      std::ostringstream xyz;
      xyz << axis.x() << " " << axis.y() << " " << axis.z();
      fail(where + "<axis xyz=\"" + xyz.str() + "\"> is zero");
    }
    j.axis = axis.normalized();
    YamlJointLimits yaml;
    if (const auto entry = yaml_.find(uj.name); entry != yaml_.end()) yaml = entry->second;

    if (yaml.max_velocity) {
      j.limits.velocity = si(uj, *yaml.max_velocity, "max_velocity");
    } else if (uj.limits && uj.limits->velocity > 0.0) {
      j.limits.velocity = uj.limits->velocity;
    } else {
      const std::string urdf_says = uj.limits ? "<limit velocity=\"" + std::to_string(uj.limits->velocity) +
                                                    "\"> (must be > 0)"
                                              : "no <limit> element";
      fail(where + "no velocity limit: " + urdf_says + " in the URDF, and no has_velocity_limits: true / "
                   "max_velocity (" + yaml_name() + ")");
    }
    if (j.type == JointType::kContinuous) {
      if (yaml.min_position) {
        throw ModelError(yaml_path_.string() + ": joint_limits." + uj.name +
                         ".has_position_limits: position limits on continuous joint '" + uj.name +
                         "' are not supported (make it revolute in the URDF)");
      }
      j.limits.lower = -std::numeric_limits<double>::infinity();
      j.limits.upper = std::numeric_limits<double>::infinity();
    } else if (yaml.min_position) {
      j.limits.lower = si(uj, *yaml.min_position, "min_position");
      j.limits.upper = si(uj, *yaml.max_position, "max_position");
    } else {
      if (!uj.limits) {
        fail(where + "no <limit> element and no has_position_limits: true / min_position, max_position (" +
             yaml_name() + ")");
      }
      j.limits.lower = uj.limits->lower;
      j.limits.upper = uj.limits->upper;
      if (!(j.limits.lower < j.limits.upper)) {
        fail(where + "<limit lower=\"" + std::to_string(j.limits.lower) + "\" upper=\"" +
             std::to_string(j.limits.upper) + "\"> is empty (missing position limits?)");
      }
    }
    j.limits.acceleration = yaml.max_acceleration ? si(uj, *yaml.max_acceleration, "max_acceleration")
                                                  : std::numeric_limits<double>::quiet_NaN();
    return j;
  }

  std::filesystem::path urdf_;
  ChainOptions options_;
  urdf::ModelInterfaceSharedPtr model_;
  std::filesystem::path yaml_path_;
  std::map<std::string, YamlJointLimits> yaml_;
};

}  // namespace

KinematicChain KinematicChain::FromUrdfFile(const std::filesystem::path& urdf,
                                            const ChainOptions& options) {
  return ChainBuilder(urdf, options).build();
}

}  // namespace dockplan::solver
