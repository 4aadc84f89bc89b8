// dockplan ik: every docking pose of one approach path, or why it has none.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "exit_codes.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct IkArgs {
  ModelFlags model;
  std::string reference_link;
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  std::vector<double> offset;
  std::string mode = "full";
  double clearance_m = solver::kDefaultClearanceM;
  bool no_collision = false;
  bool json = false;
};

nlohmann::json tcp_json(const solver::KinematicChain& chain, const solver::JointVector& q) {
  const Eigen::Isometry3d X = chain.X_RT(q);
  const Eigen::Quaterniond quaternion(X.linear());
  return {{"position_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_xyzw", {quaternion.x(), quaternion.y(), quaternion.z(), quaternion.w()}}};
}

// A value as printed with `decimals` decimals, without the "-0.0000" of a tiny negative number.
std::string fixed(double value, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
  return text;
}

std::string joint_value(const solver::Joint& joint, double value) {
  return joint.is_prismatic() ? fixed(value, 3) + " m" : fixed(value / kDegree, 1) + "°";
}

// Why a path where no seed converged has no pose: the constraint binding its nearest attempt.
std::string nearest_text(const solver::KinematicChain& chain, const solver::NearestAttempt& a) {
  const std::string short_of = "the nearest attempt stops " + fixed(a.position_error_m, 3) +
                               " m from the path and " + fixed(a.orientation_error_rad / kDegree, 1) +
                               "° from the grasp orientation";
  switch (a.binding) {
    case solver::NoPoseReason::kJointLimits: {
      const solver::Joint& j = chain.joint(a.joint);
      return "joint limits: no seed converged; " + short_of + " with " + j.name + " at " +
             joint_value(j, a.q[a.joint]) + ", outside its limits [" + joint_value(j, j.limits.lower) +
             ", " + joint_value(j, j.limits.upper) + "]";
    }
    case solver::NoPoseReason::kCollision:
      return "collision: no seed converged; " + short_of + " with " + a.link_a + " and " + a.link_b +
             " " + fixed(a.clearance_m, 3) + " m apart, closer than the clearance";
    case solver::NoPoseReason::kOutOfReach:
      return "out of reach: no seed converged; " + short_of +
             ", within the limits and clear (the path passes " + fixed(a.path_distance_m, 3) +
             " m from the " + chain.joint(0).name + " joint; the links add up to " +
             fixed(a.reach_bound_m, 3) + " m)";
    default:
      return "not found: no seed converged to a docking pose";
  }
}

std::string reason_text(const solver::DockingPoseSolver& solver, const solver::ApproachPath& path,
                        solver::NoPoseReason reason) {
  switch (reason) {
    case solver::NoPoseReason::kOutOfPlane:
      return "out of the arm's plane: this arm keeps its TCP and gripper axis in one plane that only the " +
             solver.chain().joint(solver.turning_joint()).name + " joint turns, so it docks only paths lying in "
             "such a plane; this path is " + fixed(solver.plane_distance(path), 3) + " m from the nearest";
    case solver::NoPoseReason::kOutOfReach:
      return "out of reach: the path passes farther from the first joint than any configuration reaches";
    case solver::NoPoseReason::kJointLimits:
      return "joint limits: the arm can match the grasp frame on this path only outside its limits";
    case solver::NoPoseReason::kCollision:
      return "collision: every pose within limits comes closer than the clearance";
    case solver::NoPoseReason::kSolverError:
      return "solver error: a constrained solve failed inside Ipopt, so a pose may still exist";
    default:
      return "not found: no seed converged to a docking pose";
  }
}

int run_ik(const IkArgs& args) {
  const auto chain = args.model.chain();
  std::optional<solver::ClearanceModel> clearance;
  if (!args.no_collision) clearance = args.model.clearance(chain, "ik");
  const std::string reference_link = reference_link_or_default(chain, args.reference_link);
  Eigen::Vector3d p_DR;
  try {
    p_DR = chain.X_R_fixed(reference_link).translation();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--reference-link: ") + e.what());
  }
  if (args.offset.size() != 2) throw std::invalid_argument("--offset takes two values: U V (m)");
  solver::DockingPoseOptions options;
  options.mode = args.mode == "axis" ? solver::OrientationMode::kAxis : solver::OrientationMode::kFull;
  options.roll_rad = args.roll_deg * kDegree;
  options.clearance_m = args.clearance_m;
  const solver::DockingPoseSolver solver(chain, clearance ? &*clearance : nullptr, options);
  const auto direction = solver::ApproachDirection::FromDegrees(args.heading_deg, args.pitch_deg);
  const solver::ApproachPath path(direction, args.offset[0], args.offset[1], p_DR);
  const solver::PathPoses result = solver.solve_all(path);
  std::optional<solver::NearestAttempt> nearest;
  if (result.poses.empty() && result.reason == solver::NoPoseReason::kNotFound) {
    nearest = solver.nearest_attempt(path);
  }

  if (args.json) {
    nlohmann::json poses = nlohmann::json::array();
    for (const solver::DockingPose& pose : result.poses) {
      poses.push_back({{"q", std::vector<double>(pose.q.data(), pose.q.data() + pose.q.size())},
                       {"s", pose.s_m},
                       {"residual", pose.residual},
                       {"clearance_m", std::isfinite(pose.clearance_m) ? nlohmann::json(pose.clearance_m)
                                                                       : nlohmann::json(nullptr)},
                       {"tcp", tcp_json(chain, pose.q)}});
    }
    nlohmann::json out = {{"heading_deg", args.heading_deg}, {"pitch_deg", args.pitch_deg},
                          {"roll_deg", args.roll_deg},       {"offset_m", args.offset},
                          {"mode", args.mode},               {"reference_link", reference_link},
                          {"poses", poses}};
    if (result.poses.empty()) out["reason"] = std::string(solver::to_string(result.reason));
    if (solver.docks_in_plane_only()) out["plane_distance_m"] = solver.plane_distance(path);
    if (nearest && nearest->binding != solver::NoPoseReason::kNone) {
      out["nearest_attempt"] = {
          {"binding", std::string(solver::to_string(nearest->binding))},
          {"q", std::vector<double>(nearest->q.data(), nearest->q.data() + nearest->q.size())},
          {"position_error_m", nearest->position_error_m},
          {"orientation_error_deg", nearest->orientation_error_rad / kDegree},
          {"joint", nearest->joint >= 0 ? nlohmann::json(chain.joint(nearest->joint).name) : nlohmann::json(nullptr)},
          {"clearance_m", nearest->binding == solver::NoPoseReason::kCollision
                              ? nlohmann::json(nearest->clearance_m)
                              : nlohmann::json(nullptr)},
          {"path_distance_m", nearest->path_distance_m},
          {"reach_bound_m", nearest->reach_bound_m}};
    }
    std::cout << out.dump(2) << "\n";
    return result.poses.empty() ? kExitNo : kExitOk;
  }
  std::printf("path heading %.2f deg, pitch %.2f deg, roll %.2f deg, offset (%.3f, %.3f) m, mode %s, "
              "reference link %s\n",
              args.heading_deg, args.pitch_deg, args.roll_deg, args.offset[0], args.offset[1],
              args.mode.c_str(), reference_link.c_str());
  if (result.poses.empty()) {
    const std::string why = nearest && nearest->binding != solver::NoPoseReason::kNone
                                ? nearest_text(chain, *nearest)
                                : reason_text(solver, path, result.reason);
    std::printf("no docking pose: %s\n", why.c_str());
    return kExitNo;
  }
  std::printf("%zu docking %s:\n", result.poses.size(), result.poses.size() == 1 ? "pose" : "poses");
  for (const solver::DockingPose& pose : result.poses) {
    std::printf("  q [rad] =");
    for (int i = 0; i < pose.q.size(); ++i) std::printf(" %8s", fixed(pose.q[i], 4).c_str());
    std::printf("   s = %7s m   residual %.1e   clearance %s\n", fixed(pose.s_m, 4).c_str(), pose.residual,
                std::isfinite(pose.clearance_m) ? (fixed(pose.clearance_m, 4) + " m").c_str() : "not checked");
  }
  return kExitOk;
}

}  // namespace

Command add_ik_command(CLI::App& app) {
  auto args = std::make_shared<IkArgs>();
  CLI::App* sub = app.add_subcommand("ik", "Every docking pose of one approach path");
  add_model_flags(sub, &args->model, "URDF of the arm (limits and SRDF beside it)");
  sub->add_option("--reference-link", args->reference_link,
                  "Link whose origin is the DS reference point (default: base_link, else the chain's root)");
  sub->add_option("--heading", args->heading_deg, "Approach heading, deg (180 = head-on)")->required();
  sub->add_option("--pitch", args->pitch_deg, "Approach pitch, deg (> 0 ascends), within (-90, 90)")
      ->required();
  sub->add_option("--roll", args->roll_deg, "Vehicle roll about its travel axis, deg")
      ->capture_default_str();
  sub->add_option("--offset", args->offset, "Path offsets U V on the projection plane, m")
      ->expected(2)
      ->required();
  sub->add_option("--mode", args->mode, "Orientation mode: full (3 rotations) or axis (roll free)")
      ->check(CLI::IsMember({"full", "axis"}))
      ->capture_default_str();
  sub->add_option("--clearance", args->clearance_m, "Least distance arm-DS and arm-arm, m")
      ->capture_default_str();
  sub->add_flag("--no-collision", args->no_collision, "Do not check collisions");
  sub->add_flag("--json", args->json, "Print JSON: poses (q, s, residual, clearance_m, tcp), reason");
  return {sub, [args] { return run_ik(*args); }};
}

}  // namespace dockplan::apps
