// One joint distance for the IK's duplicate test, the analysis' branches and the metric: a
// continuous joint is measured the short way round, a revolute joint with limits is not.

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "reference_arm.hpp"

namespace dockplan::solver {
namespace {

constexpr double kPi = std::numbers::pi;

// slew continuous, elbow revolute over [-3π, 3π] (two turns: q and q + 2π are different), a slide.
Joint make_joint(const char* name, JointType type, const Eigen::Vector3d& axis, JointLimits limits, double x) {
  Joint joint;
  joint.name = name;
  joint.type = type;
  joint.axis = axis;
  joint.limits = limits;
  joint.X_PJ.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  return joint;
}

KinematicChain mixed_chain() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  return KinematicChain("mixed", "base", "tool",
                        {make_joint("slew", JointType::kContinuous, Eigen::Vector3d::UnitZ(), {-kInf, kInf, 1.0, 1.0}, 0.0),
                         make_joint("elbow", JointType::kRevolute, Eigen::Vector3d::UnitY(),
                                    {-3.0 * kPi, 3.0 * kPi, 1.0, 1.0}, 0.5),
                         make_joint("slide", JointType::kPrismatic, Eigen::Vector3d::UnitX(), {0.0, 0.4, 0.1, 0.1}, 0.0)},
                        X_LT);
}

JointVector config(double a, double b, double c) {
  JointVector q(3);
  q << a, b, c;
  return q;
}

TEST(JointDistance, WrappedAngleIsTheShortWayRound) {
  EXPECT_NEAR(wrapped_angle(2.0 * kPi - 0.1), -0.1, 1e-12);
  EXPECT_NEAR(wrapped_angle(-2.0 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrapped_angle(7.0 * kPi + 0.2), -kPi + 0.2, 1e-9);
  EXPECT_NEAR(wrapped_angle(0.3), 0.3, 0.0);
  EXPECT_LE(std::abs(wrapped_angle(kPi)), kPi);
  EXPECT_TRUE(std::isnan(wrapped_angle(std::numeric_limits<double>::quiet_NaN())));
}

TEST(JointDistance, OnlyContinuousJointsWrap) {
  const KinematicChain chain = mixed_chain();
  // A whole turn of the continuous slew is no move at all.
  EXPECT_NEAR(joint_distance(chain, config(0.1, 0.0, 0.0), config(0.1 + 2.0 * kPi, 0.0, 0.0)), 0.0, 1e-12);
  // 359° one way is 1° the other.
  EXPECT_NEAR(joint_distance(chain, config(-kPi + 0.01, 0.0, 0.0), config(kPi - 0.01, 0.0, 0.0)), 0.02, 1e-12);
  // The elbow's limits span two turns: q + 2π is another configuration, 2π away.
  EXPECT_NEAR(joint_distance(chain, config(0.0, 0.1, 0.0), config(0.0, 0.1 + 2.0 * kPi, 0.0)), 2.0 * kPi, 1e-12);
  // The largest single joint move, in the joint's own unit.
  EXPECT_NEAR(joint_distance(chain, config(0.0, 0.0, 0.05), config(0.01, 0.02, 0.35)), 0.3, 1e-12);
  EXPECT_TRUE(std::isnan(joint_distance(chain, config(0.0, std::nan(""), 0.0), config(0.0, 0.0, 0.0))));
}

TEST(JointDistance, TheIkDuplicateTestUsesIt) {
  const KinematicChain chain = mixed_chain();
  const DockingPoseSolver solver(chain, nullptr, {});
  EXPECT_EQ(solver.options().duplicate_tolerance_rad, kSamePoseTolerance);
  const JointVector a = config(kPi - 1e-7, 0.2, 0.1);
  EXPECT_TRUE(solver.same_pose(a, config(-kPi + 1e-7, 0.2, 0.1)));  // across the wrap
  EXPECT_TRUE(solver.same_pose(a, a + config(0.0, 0.5 * kSamePoseTolerance, 0.0)));
  EXPECT_FALSE(solver.same_pose(a, a + config(0.0, 2.0 * kSamePoseTolerance, 0.0)));
  EXPECT_FALSE(solver.same_pose(a, config(kPi - 1e-7, 0.2 + 2.0 * kPi, 0.1)));
  // A NaN entry is no pose at all, never a duplicate of one.
  EXPECT_FALSE(solver.same_pose(a, config(std::nan(""), 0.2, 0.1)));
}

TEST(JointDistance, IsZeroOnlyForEqualConfigurationsOfTheReferenceArm) {
  std::mt19937_64 rng(7);
  const KinematicChain& chain = testing::reference_chain();
  for (int k = 0; k < 200; ++k) {
    const JointVector a = testing::random_config(rng);
    const JointVector b = testing::random_config(rng);
    EXPECT_EQ(joint_distance(chain, a, a), 0.0);
    EXPECT_NEAR(joint_distance(chain, a, b), (a - b).cwiseAbs().maxCoeff(), 1e-15);
  }
}

}  // namespace
}  // namespace dockplan::solver
