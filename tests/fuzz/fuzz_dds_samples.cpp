// DDS samples as they come off the wire: the first byte picks the type, the rest is its CDR
// payload (encapsulation header first), deserialized by the generated type support, then handed
// to that type's one check: AuvState → StateIntake, JointState → JointStateMapping, PlanRequest →
// ToPlanQuery + PlanLookup::validate, CommandRequest → ToDockingCommand, JointSetpoint and
// GantrySetpoint → CommandGate::validate, PlanReply → ToPlanAnswer; the status and reply types a
// client only displays are deserialized and their phase named.
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "dockplan/hardware/command_gate.hpp"
#include "dockplan/transport/checked_type.hpp"
#include "dockplan/msg/AuvStatePubSubTypes.h"
#include "dockplan/msg/CommandReplyPubSubTypes.h"
#include "dockplan/msg/CommandRequestPubSubTypes.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/GantrySetpointPubSubTypes.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/msg/PlanReplyPubSubTypes.h"
#include "dockplan/msg/PlanRequestPubSubTypes.h"
#include "dockplan/planner/docking/vehicle_state.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/plan_conversions.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace dockplan::fuzz {
namespace {

// The reference arm's joints and the lab gantry's axes, with their limits.
const std::vector<hardware::AxisSpec>& arm_axes() {
  static const std::vector<hardware::AxisSpec> axes{{"slew", -3.0, 3.0, 1.0, 2.0},
                                                    {"shoulder", -1.5, 1.5, 1.0, 2.0},
                                                    {"elbow", -2.5, 2.5, 1.0, 2.0},
                                                    {"wrist_yaw", -2.0, 2.0, 1.5, 3.0},
                                                    {"wrist_roll", -3.0, 3.0, 1.5, 3.0}};
  return axes;
}

const std::vector<hardware::AxisSpec>& gantry_axes() {
  static const std::vector<hardware::AxisSpec> axes{
      {"x", -4.0, 4.0, 0.6, 1.0}, {"y", -2.0, 2.0, 0.6, 1.0}, {"z", -1.0, 1.0, 0.6, 1.0}};
  return axes;
}

template <typename PubSubType, typename Message>
bool deserialize(const std::uint8_t* data, std::size_t size, Message* message) {
  // As dockplan's readers decode it: through CheckedType, which drops what fastcdr refuses.
  static transport::CheckedType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, message);
}

hardware::AxisSetpoint axis_setpoint(std::vector<std::string> names, std::vector<double> position,
                                     std::vector<double> velocity, std::vector<double> acceleration) {
  return {std::move(names), std::move(position), std::move(velocity), std::move(acceleration)};
}

}  // namespace

int dds_samples(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 10;
  ++data;
  --size;
  switch (kind) {
    case 0: {
      msg::AuvState m;
      if (!deserialize<msg::AuvStatePubSubType>(data, size, &m)) return 0;
      static planner::docking::StateIntake intake;
      planner::docking::VehicleStateSample sample;
      transport::ToVehicleStateSample(m, &sample);
      (void)intake.check(&sample);
      return 0;
    }
    case 1: {
      sensor_msgs::msg::JointState m;
      if (!deserialize<sensor_msgs::msg::JointStatePubSubType>(data, size, &m)) return 0;
      static transport::JointStateMapping mapping({"slew", "shoulder", "elbow", "wrist_yaw", "wrist_roll"});
      planner::docking::JointStateSample sample;
      (void)mapping.map(m, &sample);
      return 0;
    }
    case 2: {
      msg::PlanRequest m;
      if (!deserialize<msg::PlanRequestPubSubType>(data, size, &m)) return 0;
      planner::PlanQuery query;
      if (transport::ToPlanQuery(m, &query).empty()) (void)planner::PlanLookup::validate(query);
      return 0;
    }
    case 3: {
      msg::CommandRequest m;
      if (!deserialize<msg::CommandRequestPubSubType>(data, size, &m)) return 0;
      transport::DockingCommand command;
      (void)transport::ToDockingCommand(m, &command);
      return 0;
    }
    case 4: {
      msg::JointSetpoint m;
      if (!deserialize<msg::JointSetpointPubSubType>(data, size, &m)) return 0;
      static const hardware::CommandGate gate(arm_axes());
      hardware::AxisSetpoint ordered;
      (void)gate.validate(axis_setpoint(m.names(), m.position(), m.velocity(), m.acceleration()), &ordered);
      return 0;
    }
    case 5: {
      msg::GantrySetpoint m;
      if (!deserialize<msg::GantrySetpointPubSubType>(data, size, &m)) return 0;
      static const hardware::CommandGate gate(gantry_axes());
      hardware::AxisSetpoint ordered;
      (void)gate.validate(axis_setpoint(m.axes(), m.position(), m.velocity(), m.acceleration()), &ordered);
      return 0;
    }
    case 6: {
      msg::PlanReply m;
      if (!deserialize<msg::PlanReplyPubSubType>(data, size, &m)) return 0;
      (void)transport::ToPlanAnswer(m);
      return 0;
    }
    case 7: {
      msg::DockingStatus m;
      if (!deserialize<msg::DockingStatusPubSubType>(data, size, &m)) return 0;
      (void)transport::PhaseName(m.phase());
      return 0;
    }
    default: {
      msg::CommandReply m;
      if (!deserialize<msg::CommandReplyPubSubType>(data, size, &m)) return 0;
      (void)transport::PhaseName(m.phase());
      return 0;
    }
  }
}

}  // namespace dockplan::fuzz
