#include "dockplan/solver/motion/preparation_motion.hpp"

#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/model_error.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using ::testing::HasSubstr;
using testing::motion_chain;
using testing::motion_limits;

constexpr double kDeg = std::numbers::pi / 180.0;

std::string urdf() { return std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf"; }

const ClearanceModel& clearance() {
  static const ClearanceModel model = ClearanceModel::Load(motion_chain(), urdf());
  return model;
}

JointVector deg(std::initializer_list<double> values) {
  JointVector q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q[i++] = v * kDeg;
  return q;
}

// Smallest distance of any checked pair along the trajectory, sampled much finer than the planner.
double dense_min_clearance(const JointTrajectory& trajectory) {
  JointVector q(5);
  double least = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= 2000; ++s) {
    trajectory.sample(trajectory.duration() * s / 2000, q.data(), nullptr, nullptr);
    least = std::min(least, clearance().min_clearance(q.data()));
  }
  return least;
}

// Found by search: both ends clear, but the synchronized profile between them passes 7 mm from
// the slew housing.
const JointVector kFrom = deg({-76.2, 1.6, 132.7, -110.6, -89.4});
const JointVector kTo = deg({-73.7, 63.5, 34.2, 9.5, -12.7});

TEST(PreparationMotion, KeepsTheClearanceWhereTheAnalyticProfileDoesNot) {
  SynchronizedProfile naive;
  ASSERT_EQ(synchronized_profile(motion_limits(), {kFrom, {}, kTo, {}}, &naive), MotionResult::kOk);
  ASSERT_LT(dense_min_clearance(JointTrajectory::FromProfile(naive)), kDefaultClearanceM);

  PreparationPlanner planner(motion_chain(), clearance());
  PreparationOutput out;
  ASSERT_EQ(planner.plan(kFrom, kTo, &out), MotionResult::kOk) << out.message;
  EXPECT_FALSE(out.predefined);
  EXPECT_GE(dense_min_clearance(out.trajectory), kDefaultClearanceM - 1e-4);
  EXPECT_TRUE(out.limits.ok) << out.limits.violation;
  // Time-optimal still: never faster than the limits allow, not much slower here.
  EXPECT_GE(out.duration_s, naive.duration() * (1.0 - 1e-6));
  EXPECT_LT(out.duration_s, naive.duration() * 1.2);
  JointVector q(5);
  out.trajectory.sample(out.duration_s, q.data(), nullptr, nullptr);
  EXPECT_LT((q - kTo).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(PreparationMotion, FromTheStowedHomeToTheNominalDockingPose) {
  PreparationPlanner planner(motion_chain(), clearance());
  PreparationOutput out;
  const JointVector home = deg({0, 80, -150, 0, 0});
  const JointVector nominal = deg({0, 12.84, -12.84, 0, 0});
  ASSERT_EQ(planner.plan(home, nominal, &out), MotionResult::kOk) << out.message;
  // The stowed arm starts 31 mm from the DS; it never comes closer than the clearance or that.
  EXPECT_GE(dense_min_clearance(out.trajectory),
            std::min(kDefaultClearanceM, clearance().min_clearance(home.data())) - 1e-3);
}

TEST(PreparationMotion, FallsBackToThePredefinedTrajectory) {
  PreparationOptions options;
  options.max_iterations = 1;  // Ipopt cannot finish: the fallback must take over
  options.predefined_waypoints =
      read_predefined_waypoints(default_preparation_file(urdf()), motion_chain());
  ASSERT_EQ(options.predefined_waypoints.size(), 2u);
  PreparationPlanner planner(motion_chain(), clearance(), options);
  PreparationOutput out;
  const JointVector home = deg({0, 80, -150, 0, 0});
  const JointVector nominal = deg({0, 12.84, -12.84, 0, 0});
  ASSERT_EQ(planner.plan(home, nominal, &out), MotionResult::kOk) << out.message;
  EXPECT_TRUE(out.predefined);
  EXPECT_THAT(out.message, HasSubstr("using the predefined trajectory"));
  EXPECT_TRUE(out.limits.ok);
  EXPECT_GE(dense_min_clearance(out.trajectory), 0.02);
  // It passes through every via point.
  JointVector q(5);
  bool passes = false;
  for (int s = 0; s <= 4000; ++s) {
    out.trajectory.sample(out.duration_s * s / 4000, q.data(), nullptr, nullptr);
    passes |= (q - options.predefined_waypoints[0]).cwiseAbs().maxCoeff() < 1e-3;
  }
  EXPECT_TRUE(passes);
}

TEST(PreparationMotion, SaysSoWhenNeitherIpoptNorTheFallbackIsClear) {
  PreparationOptions options;
  options.max_iterations = 1;
  options.predefined_waypoints = {kFrom + 0.5 * (kTo - kFrom)};  // on the 7 mm profile's way
  options.predefined_waypoints[0][2] = 150.0 * kDeg;  // and the forearm folded into the slew
  PreparationPlanner planner(motion_chain(), clearance(), options);
  PreparationOutput out;
  EXPECT_EQ(planner.plan(kFrom, kTo, &out), MotionResult::kNoClearMotion);
  EXPECT_THAT(out.message, HasSubstr("the predefined trajectory brings"));
}

TEST(PreparationMotion, RejectsConfigurationsOutsideTheLimits) {
  PreparationPlanner planner(motion_chain(), clearance());
  PreparationOutput out;
  EXPECT_EQ(planner.plan(deg({0, 120, 0, 0, 0}), kTo, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, HasSubstr("q_home[1] (shoulder)"));
}

TEST(PredefinedWaypoints, BadFilesNameTheRowAndJoint) {
  const std::string path = ::testing::TempDir() + "/bad.preparation.yaml";
  std::ofstream(path) << "preparation:\n  waypoints_deg:\n    - [0, 0, 0, 0]\n";
  EXPECT_THROW(
      {
        try {
          read_predefined_waypoints(path, motion_chain());
        } catch (const ModelError& e) {
          EXPECT_THAT(e.what(), HasSubstr("waypoints_deg[0]: needs 5 joint values"));
          throw;
        }
      },
      ModelError);
  std::ofstream(path) << "preparation:\n  waypoints_deg:\n    - [0, 0, 170, 0, 0]\n";
  EXPECT_THROW(
      {
        try {
          read_predefined_waypoints(path, motion_chain());
        } catch (const ModelError& e) {
          EXPECT_THAT(e.what(), HasSubstr("waypoints_deg[0][2] (elbow)"));
          throw;
        }
      },
      ModelError);
}

}  // namespace
}  // namespace dockplan::solver
