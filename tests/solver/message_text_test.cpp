// Messages are formatted by fmt into strings of any length: a long joint name (URDF names are
// unbounded) no longer cuts off the field's value and the rule, as the fixed 200- and 320-byte
// buffers of the former printf helpers did.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {
namespace {

using ::testing::AllOf;
using ::testing::EndsWith;
using ::testing::HasSubstr;

KinematicChain chain_with_joint_name(const std::string& name) {
  Joint joint;
  joint.name = name;
  joint.axis = Eigen::Vector3d::UnitZ();
  joint.limits = {-1.0, 1.0, 1.0, 2.0};
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  return KinematicChain("long", "base", "tip", {joint}, X_LT);
}

TEST(MessageText, ALongJointNameKeepsTheValueAndTheRule) {
  const std::string name(400, 'j');
  const KinematicChain chain = chain_with_joint_name(name);
  const MotionLimits limits = MotionLimits::FromChain(chain);
  MotionInput input;
  input.q0 = JointVector::Constant(1, 0.0);
  input.qf = JointVector::Constant(1, 1.5);
  std::string message;
  ASSERT_EQ(validate(limits, input, &message), MotionResult::kInvalidInput);
  EXPECT_THAT(message, AllOf(HasSubstr("qf[0] (" + name + ") = 1.5 rad"),
                             EndsWith("is outside the position limits [-1, 1] rad")));
}

TEST(MessageText, ALimitViolationNamesTheWholeJoint) {
  const std::string name(300, 'k');
  const KinematicChain chain = chain_with_joint_name(name);
  const MotionLimits limits = MotionLimits::FromChain(chain);
  // One second at 3 rad/s² from rest: beyond the 2 rad/s² limit (and soon the 1 rad/s one).
  Eigen::VectorXd knots(2);
  knots << 0.0, 1.0;
  const JointTrajectory trajectory(knots, JointVector::Zero(1), JointVector::Zero(1), Eigen::MatrixXd::Constant(1, 1, 3.0));
  const LimitCheck check = check_limits(limits, trajectory);
  ASSERT_FALSE(check.ok);
  EXPECT_THAT(check.violation, AllOf(HasSubstr("joint " + name + " at t = "), HasSubstr(" s: ")));
  EXPECT_GT(check.violation.size(), 200u) << "cut at the former buffer: " << check.violation;
}

}  // namespace
}  // namespace dockplan::solver
