// The device seam's lifecycle: wrong-order calls refused with a code and no effect,
// activate/deactivate idempotent, the command set to the measured state on activation, and the
// loopback mock's echo, offset and lost feedback.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dockplan/hardware/loopback_device.hpp"

namespace dockplan::hardware {
namespace {

std::vector<AxisSpec> two_axes() {
  return {{"a", -1.0, 1.0, 0.5, 2.0}, {"b", -2.0, 2.0, 1.0, 4.0}};
}

TEST(DeviceLifecycle, WrongOrderCallsAreRefusedWithACode) {
  LoopbackDevice device(two_axes());
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(device.read(0.0, 0.0).code, ResultCode::kWrongState);
  EXPECT_EQ(device.write(0.0, 0.0).code, ResultCode::kWrongState);
  EXPECT_EQ(device.activate().code, ResultCode::kWrongState);
  EXPECT_EQ(device.deactivate().code, ResultCode::kWrongState);
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kUnconfigured);

  ASSERT_TRUE(device.configure().ok());
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kInactive);
  EXPECT_EQ(device.configure().code, ResultCode::kWrongState);
  EXPECT_TRUE(device.read(0.0, 0.0).ok());
  const Result refused = device.write(0.0, 0.0);
  EXPECT_EQ(refused.code, ResultCode::kWrongState);
  EXPECT_NE(refused.message.find("inactive"), std::string::npos) << refused.message;
  EXPECT_EQ(device.writes(), 0u);
}

TEST(DeviceLifecycle, ActivateAndDeactivateAreIdempotent) {
  LoopbackDevice device(two_axes());
  ASSERT_TRUE(device.configure().ok());
  EXPECT_TRUE(device.deactivate().ok());  // already inactive
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kInactive);
  ASSERT_TRUE(device.activate().ok());
  EXPECT_TRUE(device.activate().ok());
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kActive);
  EXPECT_TRUE(device.write(0.01, 0.01).ok());
  EXPECT_TRUE(device.deactivate().ok());
  EXPECT_TRUE(device.deactivate().ok());
  EXPECT_EQ(device.lifecycle_state(), LifecycleState::kInactive);
  EXPECT_EQ(device.write(0.02, 0.01).code, ResultCode::kWrongState);
}

// A stale command from before the deactivation must not reach the hardware on re-activation.
TEST(DeviceLifecycle, ActivationSetsTheCommandToTheMeasuredState) {
  LoopbackDevice device(two_axes(), {.position_offset = 0.0, .lose_feedback = false,
                                     .initial_position = {0.3, -0.4}});
  ASSERT_TRUE(device.configure().ok());
  device.position_command() = {0.9, 1.9};
  device.velocity_command() = {0.4, 0.4};
  ASSERT_TRUE(device.activate().ok());
  EXPECT_EQ(device.position_command(), (std::vector<double>{0.3, -0.4}));
  EXPECT_EQ(device.velocity_command(), (std::vector<double>{0.0, 0.0}));

  device.position_command() = {0.5, 0.5};
  ASSERT_TRUE(device.write(0.01, 0.01).ok());
  ASSERT_TRUE(device.deactivate().ok());
  device.position_command() = {-0.9, -1.9};  // stale
  ASSERT_TRUE(device.read(0.02, 0.01).ok());
  ASSERT_TRUE(device.activate().ok());
  EXPECT_EQ(device.position_command(), (std::vector<double>{0.5, 0.5}));
}

TEST(DeviceLifecycle, NonFiniteCommandsAreRefusedAndNotSent) {
  LoopbackDevice device(two_axes());
  ASSERT_TRUE(device.configure().ok());
  ASSERT_TRUE(device.activate().ok());
  device.position_command()[1] = std::numeric_limits<double>::quiet_NaN();
  const Result result = device.write(0.01, 0.01);
  EXPECT_EQ(result.code, ResultCode::kInvalidCommand);
  EXPECT_NE(result.message.find("'b'"), std::string::npos) << result.message;
  EXPECT_EQ(device.writes(), 0u);
}

TEST(LoopbackDevice, EchoesCommandsWithOffsetAndCanLoseFeedback) {
  LoopbackDevice device(two_axes(), {.position_offset = 0.01, .lose_feedback = false, .initial_position = {}});
  ASSERT_TRUE(device.configure().ok());
  EXPECT_DOUBLE_EQ(device.position()[0], 0.01);
  ASSERT_TRUE(device.activate().ok());
  device.position_command() = {0.2, -0.3};
  device.velocity_command() = {0.1, 0.0};
  ASSERT_TRUE(device.write(0.01, 0.01).ok());
  ASSERT_TRUE(device.read(0.02, 0.01).ok());
  EXPECT_DOUBLE_EQ(device.position()[0], 0.21);
  EXPECT_DOUBLE_EQ(device.position()[1], -0.29);
  EXPECT_DOUBLE_EQ(device.velocity()[0], 0.1);

  device.options().lose_feedback = true;
  device.position_command() = {0.5, 0.5};
  ASSERT_TRUE(device.write(0.03, 0.01).ok());
  ASSERT_TRUE(device.read(0.04, 0.01).ok());
  EXPECT_DOUBLE_EQ(device.position()[0], 0.21);  // frozen
}

TEST(AxisDevice, RejectsBadAxes) {
  EXPECT_THROW(LoopbackDevice({{"a", 1.0, -1.0, 1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(LoopbackDevice({{"a", -1.0, 1.0, 0.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(LoopbackDevice({{"a", -1.0, 1.0, 1.0, 1.0}, {"a", -1.0, 1.0, 1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(LoopbackDevice(two_axes(), {.position_offset = 0.0, .lose_feedback = false,
                                           .initial_position = {5.0, 0.0}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::hardware
