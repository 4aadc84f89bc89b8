// Docking-pose IK: FK -> IK round trips, every pose of a path, bad input, unreachable paths.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/reach.hpp"
#include "../solver/reference_arm.hpp"

namespace dockplan::solver {
namespace {

using dockplan::testing::random_config;
using dockplan::testing::reference_chain;
using ::testing::HasSubstr;

Eigen::Vector3d reference_point() { return reference_chain().X_R_fixed("base_link").translation(); }

// The path and roll whose grasp frame the TCP has at q.
struct Target {
  ApproachPath path;
  double roll;
};

std::optional<Target> target_of(const JointVector& q) {
  const Eigen::Isometry3d X = reference_chain().X_RT(q);
  if (std::abs(X.linear()(2, 0)) > std::sin(85.0 * std::numbers::pi / 180.0)) return std::nullopt;
  const GraspedPath g = path_of_grasp(X.linear(), X.translation(), reference_point());
  return Target{ApproachPath(g.direction, g.u_m, g.v_m, reference_point()), g.roll_rad};
}

DockingPoseOptions options_with_roll(double roll) {
  DockingPoseOptions options;
  options.roll_rad = roll;
  return options;
}

TEST(PathOfGrasp, InvertsTheGraspFrame) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = random_config(rng);
    const auto target = target_of(q);
    if (!target) continue;
    const Eigen::Isometry3d X = reference_chain().X_RT(q);
    EXPECT_LT((target->path.direction().R_DG(target->roll) - X.linear()).norm(), 1e-12);
    const double s = target->path.direction().d().dot(X.translation() - target->path.p_DP());
    EXPECT_LT((target->path.point(s) - X.translation()).norm(), 1e-12);
  }
}

TEST(DockingPose, WarmFastSolveRoundTripsRandomConfigurations) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> perturb(-0.05, 0.05);
  int tried = 0, solved = 0, true_pose = 0;
  for (int k = 0; k < 500; ++k) {
    const JointVector q = random_config(rng);
    const auto target = target_of(q);
    if (!target) continue;
    ++tried;
    const DockingPoseSolver solver(reference_chain(), nullptr, options_with_roll(target->roll));
    JointVector seed = q;
    for (int i = 0; i < seed.size(); ++i) seed[i] += perturb(rng);
    const auto pose = solver.solve_fast(target->path, seed);
    if (!pose) continue;
    ++solved;
    EXPECT_LE(pose->residual, 1e-9);
    EXPECT_TRUE(reference_chain().within_limits(pose->q));
    // A 5-DOF arm on a 6-condition target has isolated poses: the warm start finds the true one,
    // except near folds where two branches lie closer than the perturbation.
    if ((pose->q - q).cwiseAbs().maxCoeff() < 1e-6) ++true_pose;
    DockingPose checked;
    EXPECT_TRUE(solver.verify(target->path, pose->q, &checked));
    EXPECT_NEAR(checked.s_m, pose->s_m, 1e-9);
  }
  ASSERT_GT(tried, 400);
  EXPECT_GE(solved, tried * 99 / 100);
  EXPECT_GE(true_pose, solved * 97 / 100);
}

TEST(DockingPose, ColdPipelineFindsAPoseOfEveryReachableTarget) {
  std::mt19937_64 rng(23);
  JointVector mid = JointVector::Zero(5);
  int tried = 0, solved = 0;
  for (int k = 0; k < 300; ++k) {
    const JointVector q = random_config(rng);
    const auto target = target_of(q);
    if (!target) continue;
    ++tried;
    const DockingPoseSolver solver(reference_chain(), nullptr, options_with_roll(target->roll));
    const auto pose = solver.solve_one(target->path, mid);
    if (!pose) continue;
    ++solved;
    EXPECT_LE(pose->residual, 1e-9);
    EXPECT_TRUE(reference_chain().within_limits(pose->q));
  }
  EXPECT_EQ(solved, tried);
}

TEST(DockingPose, SolveAllFindsTheTrueConfigurationAmongDistinctPoses) {
  std::mt19937_64 rng(29);
  for (int k = 0; k < 40; ++k) {
    const JointVector q = random_config(rng);
    const auto target = target_of(q);
    if (!target) continue;
    const DockingPoseSolver solver(reference_chain(), nullptr, options_with_roll(target->roll));
    const PathPoses all = solver.solve_all(target->path);
    ASSERT_FALSE(all.poses.empty());
    bool found = false;
    for (std::size_t a = 0; a < all.poses.size(); ++a) {
      EXPECT_LE(all.poses[a].residual, 1e-9);
      found = found || solver.same_pose(all.poses[a].q, q) ||
              (all.poses[a].q - q).cwiseAbs().maxCoeff() < 1e-6;
      for (std::size_t b = 0; b < a; ++b) EXPECT_FALSE(solver.same_pose(all.poses[a].q, all.poses[b].q));
    }
    EXPECT_TRUE(found) << "true configuration " << q.transpose() << " not among " << all.poses.size();
  }
}

TEST(DockingPose, ConstrainedSolveStaysWithinLimits) {
  std::mt19937_64 rng(31);
  int solved = 0;
  for (int k = 0; k < 30; ++k) {
    const JointVector q = random_config(rng);
    const auto target = target_of(q);
    if (!target) continue;
    const DockingPoseSolver solver(reference_chain(), nullptr, options_with_roll(target->roll));
    const auto pose = solver.solve_constrained(target->path, q + JointVector::Constant(5, 0.05));
    if (!pose) continue;
    ++solved;
    EXPECT_TRUE(reference_chain().within_limits(pose->q));
    EXPECT_LE(pose->residual, 1e-9);
  }
  EXPECT_GE(solved, 25);
}

// Ipopt reads ./ipopt.opt by default: a stray file there (here max_iter 0) must not change a
// constrained solve. Run on a new thread: the solver keeps one Ipopt application per thread, and
// only a new one would read the file.
TEST(DockingPose, ConstrainedSolveIgnoresAnIpoptOptFileInTheWorkingDirectory) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dockplan_ik_ipopt_opt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << "max_iter 0\n";
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  std::mt19937_64 rng(33);
  int tried = 0, solved = 0;
  std::thread([&] {
    for (int k = 0; k < 10; ++k) {
      const JointVector q = random_config(rng);
      const auto target = target_of(q);
      if (!target) continue;
      ++tried;
      const DockingPoseSolver solver(reference_chain(), nullptr, options_with_roll(target->roll));
      if (solver.solve_constrained(target->path, q + JointVector::Constant(5, 0.05))) ++solved;
    }
  }).join();
  std::filesystem::current_path(before);
  std::filesystem::remove_all(dir);
  ASSERT_GT(tried, 5);
  EXPECT_GE(solved, tried - 1);
}

TEST(DockingPose, AxisModeLeavesRollFreeAndStaysNearTheReference) {
  // Head-on path 10 cm up: the stretched arm (q = 0) grasps it; any wrist roll does too.
  DockingPoseOptions options;
  options.mode = OrientationMode::kAxis;
  options.reference = {0, 0, 0, 0, 0.3};
  const DockingPoseSolver solver(reference_chain(), nullptr, options);
  const ApproachPath path(ApproachDirection::FromDegrees(180, 0), 0.0, 0.10, reference_point());
  JointVector seed = JointVector::Zero(5);
  seed[4] = 0.1;
  const auto pose = solver.solve_fast(path, seed);
  ASSERT_TRUE(pose);
  EXPECT_LE(pose->residual, 1e-9);
  // The nearest pose to the reference is the reference itself: it is a docking pose in axis mode.
  EXPECT_NEAR(pose->q[4], 0.3, 1e-6);
  EXPECT_LT(pose->q.head<4>().cwiseAbs().maxCoeff(), 1e-6);
}

TEST(DockingPose, FarPathsHaveNoPoseAndSayWhy) {
  const DockingPoseSolver solver(reference_chain(), nullptr, DockingPoseOptions{});
  const ApproachDirection head_on = ApproachDirection::FromDegrees(180, 0);
  const PathPoses far = solver.solve_all(ApproachPath(head_on, 2.5, 0.0, reference_point()));
  EXPECT_TRUE(far.poses.empty());
  EXPECT_EQ(far.reason, NoPoseReason::kOutOfReach);
  const PathPoses above = solver.solve_all(ApproachPath(head_on, 0.0, 1.6, reference_point()));
  EXPECT_TRUE(above.poses.empty());
  EXPECT_NE(above.reason, NoPoseReason::kNone);
}

TEST(DockingPose, CollisionCheckingRejectsPosesInsideTheDs) {
  const ClearanceModel clearance =
      ClearanceModel::Load(reference_chain(), dockplan::testing::reference_urdf());
  const DockingPoseSolver checked(reference_chain(), &clearance, DockingPoseOptions{});
  const DockingPoseSolver unchecked(reference_chain(), nullptr, DockingPoseOptions{});
  // A head-on path through the DS body's axis region: grasping it at the DS folds the arm into it.
  const ApproachPath path(ApproachDirection::FromDegrees(180, 0), 0.0, 0.10, reference_point());
  const PathPoses with = checked.solve_all(path);
  const PathPoses without = unchecked.solve_all(path);
  ASSERT_FALSE(without.poses.empty());
  for (const DockingPose& pose : with.poses) EXPECT_GE(pose.clearance_m, 0.02);
  EXPECT_LE(with.poses.size(), without.poses.size());
  // The comparison above holds for a clearance model that does nothing. A named pose: the first
  // configuration (seed 41) within the limits with the arm inside the DS body and a grasp path.
  // Without the model it is a docking pose of its path; with it, it is refused for ds_body alone.
  std::mt19937_64 rng(41);
  std::optional<JointVector> inside;
  std::optional<Target> target;
  ClearancePair which;
  for (int k = 0; k < 20000 && !inside; ++k) {
    const JointVector q = random_config(rng);
    if (clearance.min_clearance(q.data(), &which) >= 0.0 || which.link_b != "ds_body") continue;
    target = target_of(q);
    if (target) inside = q;
  }
  ASSERT_TRUE(inside) << "no configuration inside the DS";
  const DockingPoseSolver unchecked_roll(reference_chain(), nullptr, options_with_roll(target->roll));
  const DockingPoseSolver checked_roll(reference_chain(), &clearance, options_with_roll(target->roll));
  EXPECT_TRUE(unchecked_roll.verify(target->path, *inside, nullptr));
  DockingPose verdict;
  EXPECT_FALSE(checked_roll.verify(target->path, *inside, &verdict));
  EXPECT_LE(verdict.residual, 1e-9);  // a docking pose, refused only for its clearance
  EXPECT_LT(verdict.clearance_m, 0.0);
  for (const DockingPose& pose : checked_roll.solve_all(target->path, std::span(&*inside, 1)).poses) {
    EXPECT_GT((pose.q - *inside).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_GE(pose.clearance_m, 0.02);
  }
}

// Regression: this path in axis mode reached libccd's EPA (signed distance of a penetrating pair
// during Ipopt's iterations) and aborted the process on an assertion inside FCL. It must return.
TEST(DockingPose, AxisModePathThatAbortedInFclReturnsPoses) {
  const ClearanceModel clearance =
      ClearanceModel::Load(reference_chain(), dockplan::testing::reference_urdf());
  DockingPoseOptions options;
  options.mode = OrientationMode::kAxis;
  const DockingPoseSolver solver(reference_chain(), &clearance, options);
  const PathPoses result =
      solver.solve_all(ApproachPath(ApproachDirection::FromDegrees(180, 0), 0.0, 0.1, reference_point()));
  EXPECT_FALSE(result.poses.empty()) << to_string(result.reason);
  for (const DockingPose& pose : result.poses) EXPECT_GE(pose.clearance_m, options.clearance_m);
}

// Many axis-mode paths with collision checking (the analysis' and the on-demand solver's call):
// the process survives every one, and what comes back is within limits and clear.
TEST(DockingPose, RandomAxisModePathsWithClearanceNeverAbort) {
  const ClearanceModel clearance =
      ClearanceModel::Load(reference_chain(), dockplan::testing::reference_urdf());
  DockingPoseOptions options;
  options.mode = OrientationMode::kAxis;
  const DockingPoseSolver solver(reference_chain(), &clearance, options);
  // Around the path that aborted (each collision-checked axis-mode solve_all costs seconds:
  // Ipopt with clearance constraints); the clearance tests cover the shapes at random.
  std::mt19937_64 rng(1311);
  std::uniform_real_distribution<double> heading(170.0, 190.0), pitch(-10.0, 10.0), u(-0.2, 0.2),
      v(-0.1, 0.3);
  int with_poses = 0;
  for (int k = 0; k < 3; ++k) {
    const ApproachPath path(ApproachDirection::FromDegrees(heading(rng), pitch(rng)), u(rng), v(rng),
                            reference_point());
    const PathPoses result = solver.solve_all(path);
    with_poses += result.poses.empty() ? 0 : 1;
    for (const DockingPose& pose : result.poses) {
      EXPECT_TRUE(reference_chain().within_limits(pose.q));
      EXPECT_GE(pose.clearance_m, options.clearance_m);
    }
  }
  EXPECT_GT(with_poses, 0);  // the sample reaches paths with collision-checked poses
}

// A planar arm whose seven elbows may not straighten (limits 0.4 .. 2π - 0.4 rad): its farthest
// reach is a zigzag near the limit corners, where a sampled search can stop short. A path through
// the tip of the farthest corner has a docking pose there; reach_check() must not call it out of
// reach, and the sound bound holds.
TEST(DockingPose, ReachCheckNeverRejectsAPathWithADockingPose) {
  std::vector<Joint> joints;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  joints.push_back({"slew", JointType::kRevolute, Eigen::Vector3d::UnitZ(), X_PJ,
                    {-std::numbers::pi, std::numbers::pi, 1.0, 1.0}});
  X_PJ.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  for (int i = 1; i <= 7; ++i) {
    joints.push_back({"elbow" + std::to_string(i), JointType::kRevolute, Eigen::Vector3d::UnitZ(), X_PJ,
                      {0.4, 2.0 * std::numbers::pi - 0.4, 1.0, 1.0}});
  }
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  X_LT.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const KinematicChain chain("zigzag", "root", "tip", joints, X_LT);

  JointVector farthest = JointVector::Zero(8);
  double farthest_m = 0.0;
  for (int corner = 0; corner < 128; ++corner) {
    JointVector q = JointVector::Zero(8);
    for (int i = 1; i <= 7; ++i) q[i] = (corner >> (i - 1)) & 1 ? 0.4 : 2.0 * std::numbers::pi - 0.4;
    const double d = chain.X_RT(q).translation().head<2>().norm();
    if (d > farthest_m) farthest_m = d, farthest = q;
  }
  const Eigen::Isometry3d X = chain.X_RT(farthest);
  const GraspedPath g = path_of_grasp(X.linear(), X.translation(), Eigen::Vector3d::Zero());
  const ApproachPath path(g.direction, g.u_m, g.v_m, Eigen::Vector3d::Zero());
  DockingPoseOptions options;
  options.roll_rad = g.roll_rad;
  const DockingPoseSolver solver(chain, nullptr, options);
  EXPECT_TRUE(solver.verify(path, farthest, nullptr));
  EXPECT_EQ(solver.reach_check(path), NoPoseReason::kNone);
  const PathPoses found = solver.solve_all(path, std::span(&farthest, 1));
  EXPECT_FALSE(found.poses.empty()) << to_string(found.reason);
  EXPECT_LE(farthest_m, reach_upper_bound(chain));
}

// solve_all says how many Ipopt runs it spent: none in full mode on this 5-joint arm without
// clearance (its poses are isolated points, which Ipopt cannot move into the limits), some in axis
// mode (a continuum). analysis_bench's Ipopt cases rely on this count.
TEST(DockingPose, SolveAllCountsItsIpoptRuns) {
  const ApproachPath path(ApproachDirection::FromDegrees(180, 0), 0.1, 0.2, reference_point());
  DockingPoseOptions full;
  full.constrained_attempts = 8;
  EXPECT_EQ(DockingPoseSolver(reference_chain(), nullptr, full).solve_all(path).constrained_solves, 0);
  DockingPoseOptions axis = full;
  axis.mode = OrientationMode::kAxis;
  const PathPoses result = DockingPoseSolver(reference_chain(), nullptr, axis).solve_all(path);
  EXPECT_GT(result.constrained_solves, 0);
  EXPECT_LE(result.constrained_solves, 8);
  DockingPoseOptions none = axis;
  none.constrained_attempts = 0;
  EXPECT_EQ(DockingPoseSolver(reference_chain(), nullptr, none).solve_all(path).constrained_solves, 0);
}

TEST(DockingPose, BadInputGetsClearErrors) {
  const DockingPoseSolver solver(reference_chain(), nullptr, DockingPoseOptions{});
  const ApproachPath path(ApproachDirection::FromDegrees(180, 0), 0.0, 0.1, reference_point());
  const auto message = [](auto call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message([&] { solver.solve_fast(path, JointVector::Zero(4)); }),
              HasSubstr("seed = 4 entries"));
  JointVector nan_seed = JointVector::Zero(5);
  nan_seed[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message([&] { solver.solve_constrained(path, nan_seed); }), HasSubstr("non-finite"));
  const JointVector short_start = JointVector::Zero(3);
  EXPECT_THAT(message([&] { solver.solve_all(path, std::span(&short_start, 1)); }),
              HasSubstr("warm start = 3 entries"));
  DockingPoseOptions bad;
  bad.clearance_m = -1;
  EXPECT_THAT(message([&] { DockingPoseSolver(reference_chain(), nullptr, bad); }),
              HasSubstr("clearance_m = -1"));
  bad = {};
  bad.joint_weights = {1, 2};
  EXPECT_THAT(message([&] { DockingPoseSolver(reference_chain(), nullptr, bad); }),
              HasSubstr("joint_weights = 2 entries"));
  // Undefined plane basis and NaN offsets are refused before any solve.
  EXPECT_THAT(message([] { ApproachDirection::FromDegrees(180, 90); }), HasSubstr("pitch_deg"));
  EXPECT_THAT(message([] { ApproachDirection(std::nan(""), 0); }), HasSubstr("heading"));
  EXPECT_THAT(message([&] {
                ApproachPath(ApproachDirection::FromDegrees(180, 0), std::nan(""), 0, reference_point());
              }),
              HasSubstr("u = nan"));
}

}  // namespace
}  // namespace dockplan::solver
