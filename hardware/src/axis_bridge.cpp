#include "dockplan/hardware/axis_bridge.hpp"

#include <cmath>

#include "dockplan/msg/GantrySetpointPubSubTypes.h"
#include "dockplan/msg/GantryStatePubSubTypes.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/transport/topic.hpp"
#include "dockplan/transport/topic_qos.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "dockplan/transport/stamp.hpp"

namespace dockplan::hardware {

BridgeCore::BridgeCore(AxisDevice& device, BridgeOptions options)
    : device_(device), options_(std::move(options)), gate_(device.axes(), options_.gate) {}

Result BridgeCore::start(double now_s) {
  if (device_.lifecycle_state() == LifecycleState::kUnconfigured) {
    if (Result r = device_.configure(); !r.ok()) return r;
  }
  if (Result r = device_.read(now_s, 0.0); !r.ok()) return r;
  if (Result r = device_.activate(); !r.ok()) return r;
  gate_.reset(device_.position(), now_s);
  std::lock_guard lock(mutex_);
  has_pending_ = false;  // nothing from before the start reaches the device
  return Result::Ok();
}

Result BridgeCore::stop() { return device_.deactivate(); }

void BridgeCore::offer(const AxisSetpoint& setpoint) {
  AxisSetpoint ordered;
  const std::string why = gate_.validate(setpoint, &ordered);  // validate() reads only the fixed axes
  std::lock_guard lock(mutex_);
  ++counters_.received;
  if (!why.empty()) {
    ++counters_.refused;
    counters_.last_refusal = why;
    if (options_.on_refused) options_.on_refused(why);
    return;
  }
  pending_ = std::move(ordered);
  has_pending_ = true;
}

Result BridgeCore::cycle(double now_s, double period_s) {
  Result first = device_.read(now_s, period_s);
  bool fresh = false;
  {
    std::lock_guard lock(mutex_);
    ++counters_.cycles;
    if (!first.ok()) ++counters_.device_errors;
    if (has_pending_) {
      std::swap(scratch_, pending_);
      has_pending_ = false;
      fresh = true;
    }
  }
  if (fresh) gate_.accept(scratch_, now_s);
  const bool was_holding = gate_.holding();
  gate_.command(now_s, period_s, &device_.position_command(), &device_.velocity_command());
  if (device_.lifecycle_state() == LifecycleState::kActive) {
    Result r = device_.write(now_s, period_s);
    if (!r.ok()) {
      std::lock_guard lock(mutex_);
      ++counters_.device_errors;
      if (first.ok()) first = std::move(r);
    }
  }
  if (!was_holding && gate_.holding()) {
    std::lock_guard lock(mutex_);
    ++counters_.holds;
  }
  return first;
}

BridgeCounters BridgeCore::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

// ---- arm ----

struct ArmBridge::Endpoints {
  transport::Writer<sensor_msgs::msg::JointStatePubSubType> states;
  transport::Reader<msg::JointSetpointPubSubType> setpoints;
  sensor_msgs::msg::JointState state;

  Endpoints(transport::Participant& p, BridgeCore& core)
      : states(p, transport::topics::kJointStates, transport::qos::kState),
        setpoints(p, transport::topics::kJointSetpoint, transport::qos::kStreamReader,
                  [&core](msg::JointSetpoint& s, const eprosima::fastdds::dds::SampleInfo&) {
                    core.offer({std::move(s.names()), std::move(s.position()), std::move(s.velocity()),
                                std::move(s.acceleration())});
                  }) {}
};

ArmBridge::ArmBridge(transport::Participant& participant, AxisDevice& device, BridgeOptions options)
    : core_(device, std::move(options)), endpoints_(std::make_unique<Endpoints>(participant, core_)) {
  for (const auto& a : device.axes()) endpoints_->state.name().push_back(a.name);
}

ArmBridge::~ArmBridge() = default;

Result ArmBridge::cycle(double now_s, double period_s) {
  Result r = core_.cycle(now_s, period_s);
  auto& state = endpoints_->state;
  state.header().stamp(transport::ToStamp(now_s + core_.options().stamp_offset_s));
  state.position(core_.device().position());
  state.velocity(core_.device().velocity());
  state.effort().clear();  // effort-free arm: sensor_msgs allows an empty effort
  endpoints_->states.write(state);
  return r;
}

// ---- gantry ----

struct GantryBridge::Endpoints {
  transport::Writer<msg::GantryStatePubSubType> states;
  transport::Reader<msg::GantrySetpointPubSubType> setpoints;
  msg::GantryState state;

  Endpoints(transport::Participant& p, BridgeCore& core)
      : states(p, transport::topics::kGantryState, transport::qos::kState),
        setpoints(p, transport::topics::kGantrySetpoint, transport::qos::kState,
                  [&core](msg::GantrySetpoint& s, const eprosima::fastdds::dds::SampleInfo&) {
                    core.offer({std::move(s.axes()), std::move(s.position()), std::move(s.velocity()),
                                std::move(s.acceleration())});
                  }) {}
};

GantryBridge::GantryBridge(transport::Participant& participant, AxisDevice& device, BridgeOptions options)
    : core_(device, std::move(options)), endpoints_(std::make_unique<Endpoints>(participant, core_)) {
  for (const auto& a : device.axes()) endpoints_->state.axes().push_back(a.name);
}

GantryBridge::~GantryBridge() = default;

Result GantryBridge::cycle(double now_s, double period_s) {
  Result r = core_.cycle(now_s, period_s);
  auto& state = endpoints_->state;
  state.stamp(transport::ToStamp(now_s + core_.options().stamp_offset_s));
  state.position(core_.device().position());
  state.velocity(core_.device().velocity());
  endpoints_->states.write(state);
  return r;
}

}  // namespace dockplan::hardware
