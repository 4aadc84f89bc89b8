// dockplan model: what a URDF chain is: joints, axes, limits, reach, TCP pose at zero.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/reach.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

struct ModelArgs {
  ModelFlags model;
  bool json = false;
};

// +0.0 turns a negative zero (from eulerAngles, products with -1) into a plain zero for people.
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}; }

// Roll, pitch, yaw (rad) of a rotation R = Rz(yaw) Ry(pitch) Rx(roll), as URDF's rpy.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)) + 0.0, pitch + 0.0, std::atan2(R(1, 0), R(0, 0)) + 0.0};
}

// A limit for JSON: a number, or null for the open ends of a continuous joint and a limit not given.
nlohmann::json limit(double value) { return std::isfinite(value) ? nlohmann::json(value) : nullptr; }

nlohmann::json to_json(const solver::KinematicChain& chain, double reach_m,
                       const Eigen::Isometry3d& X_RT) {
  nlohmann::json joints = nlohmann::json::array();
  for (const solver::Joint& j : chain.joints()) {
    joints.push_back({{"name", j.name},
                      {"type", solver::to_string(j.type)},
                      {"axis", vec(j.axis)},
                      {"lower", limit(j.limits.lower)},
                      {"upper", limit(j.limits.upper)},
                      {"velocity", j.limits.velocity},
                      {"acceleration", limit(j.limits.acceleration)}});
  }
  const Eigen::Quaterniond quaternion(X_RT.linear());
  const Eigen::Vector3d rpy = rpy_of(X_RT.linear());
  return {{"model", chain.model_name()},
          {"root", chain.root_link()},
          {"tip", chain.tip_link()},
          {"dof", chain.dof()},
          {"joints", joints},
          {"reach_m", reach_m},
          {"limits_file", chain.limits_file().empty() ? nlohmann::json(nullptr) : nlohmann::json(chain.limits_file().string())},
          {"tcp_at_zero",
           {{"position_m", vec(X_RT.translation())},
            {"rpy_rad", vec(rpy)},
            {"quaternion_xyzw", {quaternion.x(), quaternion.y(), quaternion.z(), quaternion.w()}}}}};
}

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "-";
  if (!std::isfinite(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

void print_text(const solver::KinematicChain& chain, const std::string& urdf, double reach_m,
                const Eigen::Isometry3d& X_RT) {
  std::printf("model %s (%s): chain %s -> %s, %d joints\n", chain.model_name().c_str(),
              urdf.c_str(), chain.root_link().c_str(), chain.tip_link().c_str(), chain.dof());
  std::printf("  %-12s %-10s %-16s %10s %10s %10s %10s\n", "joint", "type", "axis", "lower",
              "upper", "velocity", "accel");
  for (const solver::Joint& j : chain.joints()) {
    const std::string axis = "(" + fixed(j.axis.x(), 2) + " " + fixed(j.axis.y(), 2) + " " +
                             fixed(j.axis.z(), 2) + ")";
    std::printf("  %-12s %-10s %-16s %10s %10s %10s %10s\n", j.name.c_str(),
                std::string(solver::to_string(j.type)).c_str(), axis.c_str(),
                fixed(j.limits.lower, 3).c_str(), fixed(j.limits.upper, 3).c_str(),
                fixed(j.limits.velocity, 3).c_str(), fixed(j.limits.acceleration, 3).c_str());
  }
  std::printf("  units: rad, rad/s, rad/s^2 (m, m/s, m/s^2 for prismatic joints)\n");
  if (chain.limits_file().empty()) {
    std::printf("limits: from the URDF; no joint_limits.yaml beside it, so no acceleration limits "
                "(motion and the acceleration-aware metric need them)\n");
  } else {
    std::printf("limits: %s over the URDF's%s\n", chain.limits_file().string().c_str(),
                chain.has_acceleration_limits() ? "" : "; '-': no acceleration limit (motion needs one)");
  }
  std::printf("reach: %.3f m (largest distance from the %s axis to the TCP)\n", reach_m,
              chain.joint(0).name.c_str());
  const Eigen::Vector3d p = X_RT.translation();
  const Eigen::Vector3d rpy = rpy_of(X_RT.linear()) * (180.0 / std::numbers::pi);
  std::printf("TCP at q = 0: position (%.4f, %.4f, %.4f) m, rpy (%.2f, %.2f, %.2f) deg\n", p.x(),
              p.y(), p.z(), rpy.x(), rpy.y(), rpy.z());
}

}  // namespace

Command add_model_command(CLI::App& app) {
  auto args = std::make_shared<ModelArgs>();
  CLI::App* sub = app.add_subcommand("model", "Show a URDF chain: joints, limits, reach, TCP at zero");
  sub->add_option("MODEL", args->model.model, "URDF file (limits file beside it: <stem>.joint_limits.yaml)")
      ->required();
  add_model_flags(sub, &args->model, "", false);
  sub->add_flag("--json", args->json, "Print JSON instead of text");
  return {sub, [args]() {
            const auto chain = args->model.chain();
            const double reach_m = solver::reach(chain);
            const Eigen::Isometry3d X_RT = chain.X_RT(solver::JointVector::Zero(chain.dof()));
            if (args->json) {
              std::cout << to_json(chain, reach_m, X_RT).dump(2) << "\n";
            } else {
              print_text(chain, args->model.model, reach_m, X_RT);
            }
            return 0;
          }};
}

}  // namespace dockplan::apps
