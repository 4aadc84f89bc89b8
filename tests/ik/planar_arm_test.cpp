// Axis mode on a yaw-pitch-pitch-roll arm (models/ypr_4dof.urdf): the wrist roll moves neither the
// TCP nor its x axis, and the TCP stays in the arm's plane through the yaw axis. Exact docking
// poses of in-plane paths are found, once each (not once per roll angle), and a path out of the
// plane is told so.

#include <cmath>
#include <map>
#include <optional>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {
namespace {

const KinematicChain& chain_of(const std::string& arm) {
  static std::map<std::string, KinematicChain> chains;
  auto it = chains.find(arm);
  if (it == chains.end()) {
    it = chains.emplace(arm, KinematicChain::FromUrdfFile(std::string(DOCKPLAN_SOURCE_DIR) + "/models/" + arm + ".urdf"))
             .first;
  }
  return it->second;
}

DockingPoseOptions axis_mode() {
  DockingPoseOptions options;
  options.mode = OrientationMode::kAxis;
  return options;
}

// The approach path along which the TCP, at q, holds the grasp (its x axis against the travel).
ApproachPath path_through(const KinematicChain& chain, const JointVector& q, double du = 0.0) {
  const Eigen::Isometry3d X = chain.X_RT(q);
  const Eigen::Vector3d p_DR = chain.X_R_fixed("base_link").translation();
  const GraspedPath g = path_of_grasp(X.linear(), X.translation(), p_DR);
  return ApproachPath(g.direction, g.u_m + du, g.v_m, p_DR);
}

JointVector config(std::initializer_list<double> values) {
  JointVector q(static_cast<int>(values.size()));
  int i = 0;
  for (const double v : values) q[i++] = v;
  return q;
}

TEST(PlanarArm, YawPitchPitchRollIsPlanarWithAFreeRoll) {
  const DockingPoseSolver solver(chain_of("ypr_4dof"), nullptr, axis_mode());
  EXPECT_TRUE(solver.docks_in_plane_only());
  ASSERT_EQ(solver.free_joints().size(), 1u);
  EXPECT_EQ(chain_of("ypr_4dof").joint(solver.free_joints()[0]).name, "wrist_roll");
}

TEST(PlanarArm, PlanarityIsJudgedFromTheChain) {
  EXPECT_FALSE(DockingPoseSolver(chain_of("hitl_4dof"), nullptr, axis_mode()).docks_in_plane_only());
  EXPECT_TRUE(DockingPoseSolver(chain_of("hitl_4dof"), nullptr, axis_mode()).free_joints().empty());
  EXPECT_FALSE(DockingPoseSolver(chain_of("reference_5dof"), nullptr, axis_mode()).docks_in_plane_only());
  // Planar in full mode too (where it needs a roll it does not have), but its roll is not free there.
  EXPECT_TRUE(DockingPoseSolver(chain_of("ypr_4dof"), nullptr, DockingPoseOptions{}).free_joints().empty());
  // The rail arm: a rail along the yaw axis, three pitches and a roll about the TCP x axis.
  const DockingPoseSolver rail(chain_of("rail_6dof"), nullptr, DockingPoseOptions{});
  EXPECT_TRUE(rail.docks_in_plane_only());
  EXPECT_EQ(chain_of("rail_6dof").joint(rail.turning_joint()).name, "yaw");
}

TEST(PlanarArm, FindsTheExactPoseOfAnInPlanePath) {
  const KinematicChain& chain = chain_of("ypr_4dof");
  const DockingPoseSolver solver(chain, nullptr, axis_mode());
  const JointVector q_true = config({0.4, 0.3, -0.5, 1.0});
  const ApproachPath path = path_through(chain, q_true);
  EXPECT_LT(solver.plane_distance(path), 1e-12);
  const PathPoses found = solver.solve_all(path);
  ASSERT_FALSE(found.poses.empty()) << to_string(found.reason);
  bool has_true = false;
  for (const DockingPose& pose : found.poses) {
    EXPECT_LT(pose.residual, 1e-9);
    has_true |= (pose.q.head<3>() - q_true.head<3>()).norm() < 1e-6;
  }
  EXPECT_TRUE(has_true);
  // The roll is free: poses differing only in it are one pose, so none differ only there.
  for (std::size_t a = 0; a < found.poses.size(); ++a) {
    for (std::size_t b = a + 1; b < found.poses.size(); ++b) {
      EXPECT_GT((found.poses[a].q.head<3>() - found.poses[b].q.head<3>()).norm(), 1e-3);
    }
  }
}

TEST(PlanarArm, ColdPipelineFindsEveryInPlaneTarget) {
  const KinematicChain& chain = chain_of("ypr_4dof");
  const DockingPoseSolver solver(chain, nullptr, axis_mode());
  std::mt19937_64 rng(11);
  int tried = 0;
  for (int k = 0; k < 60; ++k) {
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      q[i] = std::uniform_real_distribution<double>(0.9 * chain.joint(i).limits.lower,
                                                    0.9 * chain.joint(i).limits.upper)(rng);
    }
    // Travel directions within ±85° of horizontal, as path_of_grasp() needs.
    if (std::abs(chain.X_RT(q).linear()(2, 0)) > std::sin(85.0 * std::numbers::pi / 180.0)) continue;
    ++tried;
    const PathPoses found = solver.solve_all(path_through(chain, q));
    EXPECT_FALSE(found.poses.empty()) << "target " << k << ": " << to_string(found.reason);
  }
  EXPECT_GT(tried, 40);
}

TEST(PlanarArm, RailArmInFullModeFindsEveryTargetCold) {
  const KinematicChain& chain = chain_of("rail_6dof");
  std::mt19937_64 rng(3);
  const Eigen::Vector3d p_DR = chain.X_R_fixed("base_link").translation();
  int tried = 0;
  for (int k = 0; k < 40; ++k) {
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const auto& l = chain.joint(i).limits;
      q[i] = std::uniform_real_distribution<double>(std::max(0.9 * l.lower, -3.0), std::min(0.9 * l.upper, 3.0))(rng);
    }
    const Eigen::Isometry3d X = chain.X_RT(q);
    if (std::abs(X.linear()(2, 0)) > std::sin(85.0 * std::numbers::pi / 180.0)) continue;
    ++tried;
    const GraspedPath g = path_of_grasp(X.linear(), X.translation(), p_DR);
    DockingPoseOptions options;
    options.roll_rad = g.roll_rad;
    const DockingPoseSolver solver(chain, nullptr, options);
    const ApproachPath path(g.direction, g.u_m, g.v_m, p_DR);
    EXPECT_TRUE(solver.solve_one(path, JointVector::Zero(chain.dof()))) << "target " << k;
  }
  EXPECT_GT(tried, 25);
}

// The grasp of a random configuration within the whole joint box (continuous joints within ±π),
// with the options of its roll; nothing when it faces within 5° of vertical (path_of_grasp).
struct RailTarget {
  JointVector q;
  ApproachPath path;
  DockingPoseOptions options;
};
std::optional<RailTarget> rail_target(const KinematicChain& chain, const JointVector& q) {
  const Eigen::Isometry3d X = chain.X_RT(q);
  if (std::abs(X.linear()(2, 0)) > std::sin(85.0 * std::numbers::pi / 180.0)) return std::nullopt;
  const Eigen::Vector3d p_DR = chain.X_R_fixed("base_link").translation();
  const GraspedPath g = path_of_grasp(X.linear(), X.translation(), p_DR);
  DockingPoseOptions options;
  options.roll_rad = g.roll_rad;
  return RailTarget{q, ApproachPath(g.direction, g.u_m, g.v_m, p_DR), options};
}

JointVector random_within_limits(const KinematicChain& chain, std::mt19937_64& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& l = chain.joint(i).limits;
    q[i] = std::uniform_real_distribution<double>(std::max(l.lower, -std::numbers::pi),
                                                  std::min(l.upper, std::numbers::pi))(rng);
  }
  return q;
}

// Near the rail's ends and the yaw's limits the two-dimensional pose family (rail and s slide
// the grasp point together) leaves the limits wherever LM meets it; the walk towards the seed
// has to bring it back, which needs independent docking rows: the turning joint held.
TEST(PlanarArm, RailArmFindsTargetsNearItsLimitsCold) {
  const KinematicChain& chain = chain_of("rail_6dof");
  JointVector mid(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& l = chain.joint(i).limits;
    mid[i] = std::isfinite(l.lower) ? 0.5 * (l.lower + l.upper) : 0.0;
  }
  std::mt19937_64 rng(1);
  int tried = 0;
  while (tried < 300) {
    const auto target = rail_target(chain, random_within_limits(chain, rng));
    if (!target) continue;
    ++tried;
    const DockingPoseSolver solver(chain, nullptr, target->options);
    EXPECT_TRUE(solver.solve_one(target->path, mid)) << "target " << tried << ": q = " << target->q.transpose();
  }
}

// A warm start past the rail's end: the nearest docking pose has the rail at its stop, where
// Ipopt's default bound relaxation left it a hair beyond the limit and off the docking tolerance.
TEST(PlanarArm, RailArmConstrainedSolveEndsAtTheRailsStop) {
  const KinematicChain& chain = chain_of("rail_6dof");
  std::mt19937_64 rng(5);
  int tried = 0;
  while (tried < 10) {
    JointVector q = random_within_limits(chain, rng);
    q[0] = chain.joint(0).limits.upper;
    const auto target = rail_target(chain, q);
    if (!target) continue;
    ++tried;
    const DockingPoseSolver solver(chain, nullptr, target->options);
    JointVector warm = q;
    warm[0] += 0.05;
    const auto pose = solver.solve_constrained(target->path, warm);
    ASSERT_TRUE(pose) << "q = " << q.transpose();
    EXPECT_TRUE(chain.within_limits(pose->q));
    EXPECT_LE(pose->residual, 1e-9);
  }
}

TEST(PlanarArm, APathOutOfThePlaneIsToldSo) {
  const KinematicChain& chain = chain_of("ypr_4dof");
  const DockingPoseSolver solver(chain, nullptr, axis_mode());
  const ApproachPath off = path_through(chain, config({0.4, 0.3, -0.5, 1.0}), 0.1);
  EXPECT_NEAR(solver.plane_distance(off), 0.1, 1e-9);
  EXPECT_EQ(solver.reach_check(off), NoPoseReason::kOutOfPlane);
  const PathPoses found = solver.solve_all(off);
  EXPECT_TRUE(found.poses.empty());
  EXPECT_EQ(found.reason, NoPoseReason::kOutOfPlane);
  EXPECT_EQ(to_string(found.reason), "out of plane");
}

}  // namespace
}  // namespace dockplan::solver
