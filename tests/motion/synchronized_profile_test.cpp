#include "dockplan/solver/motion/synchronized_profile.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using testing::motion_limits;
using testing::random_q;
using testing::uniform_limits;

TEST(MinimumJointTime, TrapezoidWhenTheCruiseSpeedIsReached) {
  // |Δ| = 2 >= v²/a = 0.5: T = 2/1 + 1/2.
  EXPECT_NEAR(minimum_joint_time(0.0, 0.0, 2.0, 1.0, 2.0), 2.5, 1e-12);
  EXPECT_NEAR(minimum_joint_time(1.0, 0.0, -1.0, 1.0, 2.0), 2.5, 1e-12);
}

TEST(MinimumJointTime, TriangleBelowTheCruiseSpeed) {
  // |Δ| = 0.25 < v²/a = 0.5: T = 2 sqrt(0.25 / 2).
  EXPECT_NEAR(minimum_joint_time(0.0, 0.0, 0.25, 1.0, 2.0), 2.0 * std::sqrt(0.125), 1e-12);
  // Exactly at the boundary both formulas agree: |Δ| = v²/a = 0.5 -> T = 1.
  EXPECT_NEAR(minimum_joint_time(0.0, 0.0, 0.5, 1.0, 2.0), 1.0, 1e-12);
}

TEST(MinimumJointTime, ZeroMoveTakesNoTime) {
  EXPECT_EQ(minimum_joint_time(0.3, 0.0, 0.3, 1.0, 2.0), 0.0);
}

TEST(MinimumJointTime, MovingStartTowardsTheTarget) {
  // v0 = 1 = vmax towards a target 2 away, a = 2: cruise 2 - 0.25 at 1, brake 0.5 s.
  EXPECT_NEAR(minimum_joint_time(0.0, 1.0, 2.0, 1.0, 2.0), 1.75 + 0.5, 1e-12);
  // Already braking distance away: just brake, T = v0/a.
  EXPECT_NEAR(minimum_joint_time(0.0, 1.0, 0.25, 1.0, 2.0), 0.5, 1e-12);
}

TEST(MinimumJointTime, MovingStartAwayFromTheTarget) {
  // v0 = -1 away from a target at +0.25: brake 0.5 s to -0.25, then triangle over 0.5 rad.
  EXPECT_NEAR(minimum_joint_time(0.0, -1.0, 0.25, 1.0, 2.0), 0.5 + 2.0 * std::sqrt(0.25), 1e-12);
}

TEST(SynchronizedProfile, OneDominantJointSetsTheTimeAndTheOthersArriveWithIt) {
  const MotionLimits L = uniform_limits(3, 1.0, 2.0);
  MotionInput in;
  in.q0 = JointVector::Zero(3);
  in.qf = JointVector(3);
  in.qf << 2.0, 0.25, -0.1;
  SynchronizedProfile p;
  ASSERT_EQ(synchronized_profile(L, in, &p), MotionResult::kOk);
  EXPECT_NEAR(p.duration(), 2.5, 1e-12);
  EXPECT_EQ(p.limiting_joint(), 0);
  JointVector q(3), v(3), a(3);
  p.sample(p.duration(), q.data(), v.data(), a.data());
  EXPECT_LT((q - in.qf).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(v.cwiseAbs().maxCoeff(), 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.joint(i).duration(), 2.5, 1e-12) << i;
  // Halfway, the stretched joints still move: they did not finish early.
  p.sample(1.25, q.data(), v.data(), a.data());
  EXPECT_GT(std::abs(v[1]), 0.0);
  EXPECT_GT(std::abs(v[2]), 0.0);
}

TEST(SynchronizedProfile, ZeroMoveIsAnEmptyProfile) {
  const MotionLimits L = uniform_limits(2, 1.0, 2.0);
  SynchronizedProfile p;
  ASSERT_EQ(synchronized_profile(L, {JointVector::Zero(2), {}, JointVector::Zero(2), {}}, &p),
            MotionResult::kOk);
  EXPECT_EQ(p.duration(), 0.0);
}

TEST(SynchronizedProfile, MinDurationStretchesEveryJoint) {
  const MotionLimits L = uniform_limits(2, 1.0, 2.0);
  MotionInput in{JointVector::Zero(2), {}, JointVector::Constant(2, 1.0), {}};
  SynchronizedProfile p;
  ASSERT_EQ(synchronized_profile(L, in, &p, nullptr, 4.0), MotionResult::kOk);
  EXPECT_DOUBLE_EQ(p.duration(), 4.0);
  JointVector q(2);
  p.sample(4.0, q.data(), nullptr, nullptr);
  EXPECT_LT((q - in.qf).cwiseAbs().maxCoeff(), 1e-12);
}

// Property: random requests on the reference arm, from rest and moving, reach the target at T*,
// and the profile as a trajectory keeps every limit when checked densely.
TEST(SynchronizedProfile, RandomRequestsReachTheTargetWithinLimits) {
  const MotionLimits& L = motion_limits();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < 300; ++c) {
    MotionInput in{random_q(rng, 0.8), JointVector::Zero(L.dof()), random_q(rng, 0.8), {}};
    if (c % 2 == 1) {
      for (int i = 0; i < L.dof(); ++i) in.v0[i] = 0.9 * unit(rng) * L.velocity()[i];
    }
    SynchronizedProfile p;
    std::string message;
    ASSERT_EQ(synchronized_profile(L, in, &p, &message), MotionResult::kOk) << message;
    JointVector q(L.dof()), v(L.dof());
    p.sample(p.duration(), q.data(), v.data(), nullptr);
    EXPECT_LT((q - in.qf).cwiseAbs().maxCoeff(), 1e-9) << "case " << c;
    const LimitCheck check = check_limits(L, JointTrajectory::FromProfile(p), 50);
    EXPECT_TRUE(check.ok) << "case " << c << ": " << check.violation;
    for (int i = 0; i < L.dof(); ++i) {
      EXPECT_GE(p.duration() * (1 + 1e-12),
                minimum_joint_time(in.q0[i], in.v0[i], in.qf[i], L.velocity()[i], L.acceleration()[i]));
    }
  }
}

}  // namespace
}  // namespace dockplan::solver
