#include "dockplan/solver/motion/motion_input.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

namespace dockplan::solver {
namespace {

// The reference arm's limits, field by field, for building bad ones.
struct LimitFields {
  JointVector lower = motion_limits().lower();
  JointVector upper = motion_limits().upper();
  JointVector velocity = motion_limits().velocity();
  JointVector acceleration = motion_limits().acceleration();
  std::vector<std::string> names = motion_limits().names();
  std::vector<bool> prismatic = motion_limits().prismatic();
  JointVector jerk;

  MotionLimits make() const {
    return MotionLimits(lower, upper, velocity, acceleration, names, prismatic, jerk);
  }
};

// The constructor's message for these fields ("" when it accepts them).
std::string refusal(const LimitFields& f) {
  try {
    f.make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MotionLimits, TheReferenceArmsLimitsAreValid) {
  EXPECT_EQ(refusal(LimitFields{}), "");
  LimitFields with_jerk;
  with_jerk.jerk = JointVector::Constant(5, 8.0);
  EXPECT_EQ(refusal(with_jerk), "");
  // A continuous joint's position limits are infinite.
  LimitFields continuous;
  continuous.lower[4] = -std::numeric_limits<double>::infinity();
  continuous.upper[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(refusal(continuous), "");
}

TEST(MotionLimits, EachBadFieldIsRefusedByNameIndexAndValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void(LimitFields&)> spoil;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](LimitFields& f) { f.upper = JointVector::Zero(4); }, "limits.upper has 4 entries, limits.lower has 5"},
      {[](LimitFields& f) { f.velocity = JointVector::Ones(6); }, "limits.velocity has 6 entries"},
      {[](LimitFields& f) { f.acceleration = JointVector(); }, "limits.acceleration has 0 entries"},
      {[](LimitFields& f) { f.names.pop_back(); }, "limits.names has 4 entries"},
      {[](LimitFields& f) { f.prismatic.push_back(false); }, "limits.prismatic has 6 entries"},
      {[](LimitFields& f) { f.jerk = JointVector::Ones(3); }, "limits.jerk has 3 entries"},
      {[&](LimitFields& f) { f.lower[1] = nan; }, "limits.lower[1] (shoulder) = nan rad"},
      {[&](LimitFields& f) { f.lower[1] = inf; }, "limits.lower[1] (shoulder) = inf rad"},
      {[&](LimitFields& f) { f.upper[3] = nan; }, "limits.upper[3] (wrist_yaw) = nan rad"},
      {[&](LimitFields& f) { f.upper[3] = -inf; }, "limits.upper[3] (wrist_yaw) = -inf rad"},
      {[](LimitFields& f) { f.lower[2] = 3.0; }, "limits.lower[2] (elbow) = 3 rad is above limits.upper[2] = 2.618 rad"},
      {[](LimitFields& f) { f.velocity[0] = 0.0; }, "limits.velocity[0] (slew) = 0 rad/s: must be finite and > 0"},
      {[&](LimitFields& f) { f.velocity[4] = inf; }, "limits.velocity[4] (wrist_roll) = inf rad/s"},
      {[](LimitFields& f) { f.acceleration[2] = -2.0; }, "limits.acceleration[2] (elbow) = -2 rad/s^2: must be finite and > 0"},
      {[&](LimitFields& f) { f.acceleration[3] = nan; }, "limits.acceleration[3] (wrist_yaw) = nan rad/s^2"},
      {[](LimitFields& f) { f.jerk = JointVector::Constant(5, 8.0); f.jerk[2] = -1.0; }, "limits.jerk[2] (elbow) = -1 rad/s^3: must be finite and > 0"},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    LimitFields f;
    cases[c].spoil(f);
    EXPECT_THAT(refusal(f), HasSubstr(cases[c].expected)) << "case " << c;
  }
}

TEST(MotionLimits, WithJerkValidatesTheJerkLimits) {
  EXPECT_EQ(motion_limits().WithJerk(JointVector::Constant(5, 8.0)).jerk(), JointVector::Constant(5, 8.0));
  EXPECT_THAT([] { (void)motion_limits().WithJerk(JointVector::Constant(5, 0.0)); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("limits.jerk[0] (slew) = 0 rad/s^3")));
  EXPECT_TRUE(motion_limits().WithJerk(JointVector()).jerk().size() == 0);
}

}  // namespace
}  // namespace dockplan::solver
