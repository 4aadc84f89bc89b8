// The docking messages ↔ the controller's planner types (transport/docking_conversions.hpp): what
// only the wire can get wrong is refused by name, everything else copied field by field.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/stamp.hpp"

namespace dockplan {
namespace {

namespace docking = planner::docking;

sensor_msgs::msg::JointState joint_state(std::vector<std::string> names, std::vector<double> q,
                                         std::vector<double> qd = {}) {
  sensor_msgs::msg::JointState state;
  state.name(std::move(names));
  state.position(std::move(q));
  state.velocity(std::move(qd));
  state.header().stamp(transport::ToStamp(12.5));
  return state;
}

TEST(JointStateMappingTest, MapsByNameInAnyOrderAndIgnoresJointsTheChainLacks) {
  transport::JointStateMapping mapping({"slew", "shoulder", "elbow"});
  docking::JointStateSample sample;
  ASSERT_EQ(mapping.map(joint_state({"elbow", "finger", "slew", "shoulder"}, {3, 9, 1, 2}, {30, 90, 10, 20}), &sample), "");
  ASSERT_EQ(sample.q.size(), 3);
  EXPECT_EQ(sample.q[0], 1);
  EXPECT_EQ(sample.q[1], 2);
  EXPECT_EQ(sample.q[2], 3);
  ASSERT_EQ(sample.qd.size(), 3);
  EXPECT_EQ(sample.qd[2], 30);
  EXPECT_DOUBLE_EQ(sample.stamp_s, 12.5);
  // The same order again reuses the mapping; another order is mapped anew.
  ASSERT_EQ(mapping.map(joint_state({"slew", "shoulder", "elbow"}, {4, 5, 6}), &sample), "");
  EXPECT_EQ(sample.q[0], 4);
  EXPECT_EQ(sample.q[2], 6);
  EXPECT_EQ(sample.qd.size(), 0) << "no velocities given: none reported";
}

TEST(JointStateMappingTest, RefusesWhatOnlyTheWireCanGetWrongByName) {
  transport::JointStateMapping mapping({"slew", "shoulder"});
  docking::JointStateSample sample;
  EXPECT_NE(mapping.map(joint_state({"slew"}, {1}), &sample).find("joint 'shoulder' of the planner's model is missing"),
            std::string::npos);
  EXPECT_NE(mapping.map(joint_state({"slew", "slew", "shoulder"}, {1, 1, 2}), &sample).find("'slew' appears twice"),
            std::string::npos);
  EXPECT_NE(mapping.map(joint_state({"slew", "shoulder"}, {1}), &sample).find("position: 1 values for 2 names"),
            std::string::npos);
  EXPECT_NE(mapping.map(joint_state({"slew", "shoulder"}, {1, 2}, {1}), &sample).find("velocity: 1 values"),
            std::string::npos);
  auto late = joint_state({"slew", "shoulder"}, {1, 2});
  late.header().stamp().nanosec(1'000'000'000u);
  EXPECT_NE(mapping.map(late, &sample).find("header.stamp.nanosec = 1000000000"), std::string::npos);
  // After refusals a good message still maps.
  EXPECT_EQ(mapping.map(joint_state({"shoulder", "slew"}, {2, 1}), &sample), "");
  EXPECT_EQ(sample.q[0], 1);
}

TEST(AuvStateConversionTest, RoundTripsEveryFieldAndABadStampBecomesNaN) {
  docking::VehicleStateSample in;
  in.stamp_s = 1700000000.25;
  in.source = "usbl";
  in.p_DV = {1, 2, 3};
  in.q_DV = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  in.v_DV_mps = {0.1, 0.2, 0.3};
  in.omega_rps = {0.01, 0.02, 0.03};
  for (std::size_t k = 0; k < 36; ++k) in.covariance[k] = static_cast<double>(k);
  in.has_velocity = true;
  msg::AuvState message;
  transport::ToAuvState(in, &message);
  docking::VehicleStateSample out;
  transport::ToVehicleStateSample(message, &out);
  EXPECT_NEAR(out.stamp_s, in.stamp_s, 1e-6);
  EXPECT_EQ(out.source, "usbl");
  EXPECT_EQ(out.p_DV, in.p_DV);
  EXPECT_EQ(out.q_DV.coeffs(), in.q_DV.coeffs());
  EXPECT_EQ(out.v_DV_mps, in.v_DV_mps);
  EXPECT_EQ(out.omega_rps, in.omega_rps);
  EXPECT_EQ(out.covariance, in.covariance);
  EXPECT_TRUE(out.has_velocity);
  message.stamp().nanosec(2'000'000'000u);
  transport::ToVehicleStateSample(message, &out);
  EXPECT_TRUE(std::isnan(out.stamp_s)) << "the controller's intake refuses and counts it";
}

TEST(CommandRequestTest, OneCheckNamesTheCommandByteAndTheDirection) {
  namespace C = msg::CommandRequest_Constants;
  msg::CommandRequest request;
  transport::DockingCommand command;
  request.command(C::START);
  request.heading_rad(3.0);
  request.pitch_rad(0.1);
  ASSERT_EQ(transport::ToDockingCommand(request, &command), "");
  EXPECT_EQ(command.kind, transport::DockingCommand::Kind::kStart);
  ASSERT_TRUE(command.direction.has_value());
  EXPECT_DOUBLE_EQ(command.direction->heading(), 3.0);
  request.pitch_rad(std::nan(""));
  EXPECT_EQ(transport::ToDockingCommand(request, &command).rfind("START pitch = nan", 0), 0u);
  request.pitch_rad(0.0);
  request.heading_rad(100.0);
  EXPECT_EQ(transport::ToDockingCommand(request, &command).rfind("START heading = 100", 0), 0u);
  request.command(C::ABORT);  // the angles of other commands are ignored
  EXPECT_EQ(transport::ToDockingCommand(request, &command), "");
  EXPECT_EQ(command.kind, transport::DockingCommand::Kind::kAbort);
  EXPECT_FALSE(command.direction.has_value());
  request.command(C::RESET);
  EXPECT_EQ(transport::ToDockingCommand(request, &command), "");
  EXPECT_EQ(command.kind, transport::DockingCommand::Kind::kReset);
  request.command(9);
  EXPECT_EQ(transport::ToDockingCommand(request, &command), "command = 9: not START (1), ABORT (2) or RESET (3)");
}

TEST(StampTest, SplitsSecondsAndNeverWritesAnInvalidNanosec) {
  const auto stamp = transport::ToStamp(10.999999999999);
  EXPECT_LT(stamp.nanosec(), 1'000'000'000u);
  EXPECT_NEAR(transport::FromStamp(stamp), 11.0, 1e-9);
  EXPECT_EQ(transport::ToStamp(-1.0).sec(), 0);
  EXPECT_EQ(transport::ToStamp(std::nan("")).nanosec(), 0u);
}

TEST(JointSetpointTest, PreparedMessageIsFilledWithoutResizing) {
  msg::JointSetpoint message;
  transport::PrepareJointSetpoint({"a", "b"}, &message);
  const double* before = message.position().data();
  docking::Setpoint setpoint;
  setpoint.seq = 7;
  setpoint.stamp_s = 3.5;
  setpoint.q = solver::JointVector::Constant(2, 0.5);
  setpoint.qd = solver::JointVector::Constant(2, 0.25);
  setpoint.qdd = solver::JointVector::Constant(2, -1.0);
  transport::FillJointSetpoint(setpoint, &message);
  EXPECT_EQ(message.position().data(), before);
  EXPECT_EQ(message.seq(), 7u);
  EXPECT_EQ(message.names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(message.velocity()[1], 0.25);
  EXPECT_EQ(message.acceleration()[0], -1.0);
  EXPECT_EQ(transport::PhaseName(2), "SERVOING");
  EXPECT_EQ(transport::PhaseName(42), "UNKNOWN(42)");
}

TEST(DockingStatusTest, TheReasonNamesRejectedVehicleStates) {
  docking::StatusSnapshot status;
  status.phase = docking::Phase::kServoing;
  status.reason = "preparation done";
  status.lateral_speed_mps = 0.05;
  msg::DockingStatus message;
  transport::ToDockingStatus(status, &message);
  EXPECT_EQ(message.reason(), "preparation done");
  EXPECT_EQ(message.phase(), 2);
  EXPECT_EQ(message.lateral_speed_mps(), 0.05);
  status.rejected_samples = 3;
  status.last_rejection = "covariance[7] = -0.1: diagonal must be >= 0";
  transport::ToDockingStatus(status, &message);
  EXPECT_EQ(message.reason(), "preparation done; 3 AuvState samples rejected, the last: covariance[7] = -0.1: diagonal must be >= 0");
  EXPECT_EQ(message.rejected_samples(), 3u);
}

}  // namespace
}  // namespace dockplan
