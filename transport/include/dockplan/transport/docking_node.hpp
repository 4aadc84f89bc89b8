#pragma once
// The docking controller on DDS (docs/design.md "Data flow" 3, "DDS interface"): reads
// rt/dockplan/auv_state and rt/dockplan/joint_states into the controller, ticks it at a fixed
// rate and publishes each setpoint on rt/dockplan/joint_setpoint, publishes
// rt/dockplan/docking_status at every phase change and at the status rate, and serves the
// command service (rq/dockplan/commandRequest, rr/dockplan/commandReply).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dockplan/msg/AuvState.h"
#include "dockplan/msg/AuvStatePubSubTypes.h"
#include "dockplan/msg/CommandReply.h"
#include "dockplan/msg/CommandReplyPubSubTypes.h"
#include "dockplan/msg/CommandRequest.h"
#include "dockplan/msg/CommandRequestPubSubTypes.h"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/service.hpp"
#include "dockplan/transport/topic.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace dockplan::transport {

/// The Service trait of the command service (see service.hpp).
struct CommandService {
  using RequestType = msg::CommandRequestPubSubType;
  using ReplyType = msg::CommandReplyPubSubType;
  static constexpr std::string_view kRequestTopic = topics::kCommandRequest;
  static constexpr std::string_view kReplyTopic = topics::kCommandReply;
  static void set_internal_error(msg::CommandReply& reply, const std::string& message);
};

/// Settings of DockingNode; defaults in brackets.
struct DockingNodeOptions {
  /// Setpoint rate, Hz, in [1, 2000] [100]. The tick runs at this rate on a thread of its own
  /// (absolute-deadline sleeps on CLOCK_MONOTONIC: no drift) unless drive_clock_externally.
  double rate_hz = 100.0;
  /// Periodic status rate, Hz, in [0, 100] [10]; 0: only at phase changes. A phase change is
  /// published within 10 ms of the tick that made it.
  double status_rate_hz = 10.0;
  /// true: no threads of the node's own; the caller calls step(now_s) once per tick with its own
  /// clock (a simulator's, in simulated time). false: the node ticks on the system clock [false].
  bool drive_clock_externally = false;
  /// SCHED_FIFO priority of the tick thread, 1-99; 0 leaves the default scheduler [0]. Needs
  /// CAP_SYS_NICE; refused with a warning on the log otherwise.
  int realtime_priority = 0;
};
/// Throws std::invalid_argument naming the option and the value.
void Validate(const DockingNodeOptions& options);

/// What the node did so far (all counters since construction).
struct DockingNodeCounters {
  std::uint64_t ticks = 0;
  std::uint64_t setpoints = 0;         ///< setpoints written
  std::uint64_t failed_writes = 0;     ///< setpoints or statuses Fast DDS refused
  std::uint64_t overruns = 0;          ///< ticks that ended after the next tick's deadline
  std::uint64_t vehicle_states = 0;    ///< AuvState samples received
  std::uint64_t joint_states = 0;      ///< JointState samples received
  std::uint64_t bad_joint_states = 0;  ///< JointState samples refused at the wire (names, sizes)
  std::uint64_t statuses = 0;          ///< statuses published
  std::uint64_t commands = 0;          ///< commands answered
};

/// Wires one DockingController to DDS. The controller must outlive the node. Construction
/// creates every endpoint and, unless the clock is driven externally, starts the tick and status
/// threads; destruction stops them before any endpoint goes.
class DockingNode {
 public:
  /// status: the writer to publish the docking status on (PlanServer::status_writer(), so the
  /// process has one writer of the topic); null: the node creates its own. model_sha256 goes
  /// into every status. Throws TransportError / std::invalid_argument.
  DockingNode(Participant& participant, planner::docking::DockingController& controller,
              const DockingNodeOptions& options, std::string model_sha256,
              Writer<msg::DockingStatusPubSubType>* status = nullptr,
              std::function<void(const std::string&)> log = {});
  ~DockingNode();
  DockingNode(const DockingNode&) = delete;
  DockingNode& operator=(const DockingNode&) = delete;

  /// One tick at now_s (seconds on the caller's clock, which stamps every sample it feeds):
  /// controller tick, setpoint written, status published when due. Only with
  /// drive_clock_externally.
  void step(double now_s);

  DockingNodeCounters counters() const;
  /// The last reason a joint state was refused at the wire ("" when none was).
  std::string last_joint_state_error() const;
  const DockingNodeOptions& options() const { return options_; }

  const MatchedPeers& setpoint_readers() const { return setpoints_.matched(); }
  const MatchedPeers& vehicle_state_writers() const { return vehicle_states_.matched(); }
  const MatchedPeers& joint_state_writers() const { return joint_states_.matched(); }

 private:
  double now() const;
  void tick(double now_s);
  void publish_status_if_due(double now_s, bool force);
  void tick_loop();
  void status_loop();
  void on_vehicle_state(const msg::AuvState& state);
  void on_joint_state(const sensor_msgs::msg::JointState& state);
  void on_command(const msg::CommandRequest& request, msg::CommandReply& reply);

  planner::docking::DockingController& controller_;
  DockingNodeOptions options_;
  std::string model_sha256_;
  std::function<void(const std::string&)> log_;
  std::atomic<double> external_now_s_{0.0};

  // Control thread only.
  planner::docking::Setpoint setpoint_;
  msg::JointSetpoint setpoint_message_;
  // Status publishing (status thread, or step()).
  std::uint64_t last_changes_ = ~std::uint64_t{0};
  double next_status_s_ = 0.0;
  std::uint64_t status_seq_ = 0;
  msg::DockingStatus status_message_;
  // Listener threads.
  planner::docking::VehicleStateSample vehicle_sample_;
  planner::docking::JointStateSample joint_sample_;
  JointStateMapping joint_mapping_;
  mutable std::mutex error_mutex_;
  std::string last_joint_state_error_;

  std::atomic<std::uint64_t> ticks_{0}, setpoints_written_{0}, failed_writes_{0}, overruns_{0},
      vehicle_states_received_{0}, joint_states_received_{0}, bad_joint_states_{0}, statuses_{0},
      commands_{0};

  std::unique_ptr<Writer<msg::DockingStatusPubSubType>> own_status_;
  Writer<msg::DockingStatusPubSubType>* status_ = nullptr;
  Writer<msg::JointSetpointPubSubType> setpoints_;
  Reader<msg::AuvStatePubSubType> vehicle_states_;
  Reader<sensor_msgs::msg::JointStatePubSubType> joint_states_;
  std::unique_ptr<ServiceServer<CommandService>> commands_server_;

  std::atomic<bool> stop_{false};
  std::atomic<bool> status_wake_{false};  // a tick changed the phase: publish the status now
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  std::thread tick_thread_;
  std::thread status_thread_;
};

/// What CommandClient::send() came to.
struct CommandResult {
  CallStatus call = CallStatus::kNoService;
  bool accepted = false;
  std::string message;
  std::uint8_t phase = 0;  ///< msg::DockingStatus_Constants, after the command
};

/// A client of the command service (what `dockplan command` uses). Thread-safe.
class CommandClient {
 public:
  explicit CommandClient(Participant& participant, std::uint64_t client_id = 0);
  bool wait_for_service(std::chrono::nanoseconds timeout) const {
    return client_.wait_for_service(timeout);
  }
  /// command: msg::CommandRequest_Constants; heading and pitch (rad) only for START.
  CommandResult send(std::uint8_t command, double heading_rad, double pitch_rad,
                     std::chrono::nanoseconds timeout);

 private:
  ServiceClient<CommandService> client_;
};

}  // namespace dockplan::transport
