#include "dockplan/solver/motion/motion_input.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "dockplan/solver/motion/time_optimal_motion.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using ::testing::HasSubstr;
using testing::motion_limits;

MotionInput at_rest() {
  const int n = motion_limits().dof();
  return {JointVector::Zero(n), {}, JointVector::Constant(n, 0.5), {}};
}

std::string error_of(const MotionInput& input) {
  std::string message;
  EXPECT_EQ(validate(motion_limits(), input, &message), MotionResult::kInvalidInput);
  return message;
}

TEST(MotionInput, TargetOutsideTheLimitsNamesFieldJointAndValue) {
  MotionInput in = at_rest();
  in.qf[2] = 3.0;
  const std::string message = error_of(in);
  EXPECT_THAT(message, HasSubstr("qf[2] (elbow) = 3 rad"));
  EXPECT_THAT(message, HasSubstr("position limits [-2.618, 2.618]"));
}

TEST(MotionInput, StartVelocityBeyondTheLimit) {
  MotionInput in = at_rest();
  in.v0 = JointVector::Zero(5);
  in.v0[0] = 1.2;
  EXPECT_THAT(error_of(in), HasSubstr("v0[0] (slew) = 1.2 rad/s exceeds the velocity limit 0.8"));
}

TEST(MotionInput, NanAndInfAreNamed) {
  MotionInput in = at_rest();
  in.q0[4] = std::nan("");
  EXPECT_THAT(error_of(in), HasSubstr("q0[4] (wrist_roll) = nan: must be finite"));
  in = at_rest();
  in.v0 = JointVector::Zero(5);
  in.v0[1] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of(in), HasSubstr("v0[1] (shoulder) = inf: must be finite"));
}

TEST(MotionInput, WrongJointCount) {
  MotionInput in = at_rest();
  in.qf = JointVector::Zero(4);
  EXPECT_THAT(error_of(in), HasSubstr("qf has 4 values, the chain has 5 joints"));
}

TEST(MotionInput, AJointThatCannotStopBeforeItsLimit) {
  MotionInput in = at_rest();
  in.q0[0] = 2.5;  // 0.118 rad below the slew's upper limit
  in.v0 = JointVector::Zero(5);
  in.v0[0] = 0.79;  // braking at 2 rad/s² takes 0.156 rad
  EXPECT_THAT(error_of(in), HasSubstr("v0[0] (slew) = 0.79 rad/s: braking"));
}

TEST(MotionInput, EveryPlannerRejectsTheSameInput) {
  MotionInput in = at_rest();
  in.qf[1] = -2.0;
  SynchronizedProfile profile;
  std::string message;
  EXPECT_EQ(synchronized_profile(motion_limits(), in, &profile, &message),
            MotionResult::kInvalidInput);
  EXPECT_THAT(message, HasSubstr("qf[1] (shoulder) = -2 rad"));
  TimeOptimalMotion motion(motion_limits());
  MotionOutput out;
  EXPECT_EQ(motion.solve(in, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, HasSubstr("qf[1] (shoulder) = -2 rad"));
}

TEST(MotionInput, AValidRequestPasses) {
  std::string message;
  EXPECT_EQ(validate(motion_limits(), at_rest(), &message), MotionResult::kOk);
  EXPECT_TRUE(message.empty());
}

}  // namespace
}  // namespace dockplan::solver
