#include "dockplan/transport/docking_node.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dockplan/transport/stamp.hpp"

namespace dockplan::transport {

namespace docking = planner::docking;

namespace {

timespec add_ns(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1'000'000'000L) {
    t.tv_nsec -= 1'000'000'000L;
    ++t.tv_sec;
  }
  return t;
}

bool later(const timespec& a, const timespec& b) {
  return a.tv_sec > b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec > b.tv_nsec);
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

void CommandService::set_internal_error(msg::CommandReply& reply, const std::string& message) {
  reply.accepted(false);
  reply.message("internal error: " + message);
}

void Validate(const DockingNodeOptions& options) {
  if (!(options.rate_hz >= 1.0 && options.rate_hz <= 2000.0)) {
    throw std::invalid_argument("rate_hz = " + number(options.rate_hz) + ": must be in [1, 2000] Hz");
  }
  if (!(options.status_rate_hz >= 0.0 && options.status_rate_hz <= 100.0)) {
    throw std::invalid_argument("status_rate_hz = " + number(options.status_rate_hz) +
                                ": must be in [0, 100] Hz (0: at phase changes only)");
  }
  if (options.realtime_priority < 0 || options.realtime_priority > 99) {
    throw std::invalid_argument("realtime_priority = " + std::to_string(options.realtime_priority) +
                                ": must be in [0, 99] (0: default scheduler)");
  }
}

DockingNode::DockingNode(Participant& participant, docking::DockingController& controller,
                         const DockingNodeOptions& options, std::string model_sha256,
                         Writer<msg::DockingStatusPubSubType>* status,
                         std::function<void(const std::string&)> log)
    : controller_(controller),
      options_((Validate(options), options)),
      model_sha256_(std::move(model_sha256)),
      log_(std::move(log)),
      joint_mapping_(controller.joint_names()),
      own_status_(status ? nullptr
                         : std::make_unique<Writer<msg::DockingStatusPubSubType>>(
                               participant, topics::kDockingStatus, qos::kStatus)),
      status_(status ? status : own_status_.get()),
      setpoints_(participant, topics::kJointSetpoint, qos::kStream),
      vehicle_states_(participant, topics::kAuvState, qos::kStreamReader,
                      [this](msg::AuvState& state, const eprosima::fastdds::dds::SampleInfo&) {
                        on_vehicle_state(state);
                      }),
      joint_states_(participant, topics::kJointStates, qos::kState,
                    [this](sensor_msgs::msg::JointState& state,
                           const eprosima::fastdds::dds::SampleInfo&) { on_joint_state(state); }) {
  PrepareJointSetpoint(controller_.joint_names(), &setpoint_message_);
  status_message_.model_sha256(model_sha256_);
  commands_server_ = std::make_unique<ServiceServer<CommandService>>(
      participant, [this](const msg::CommandRequest& request, msg::CommandReply& reply) {
        on_command(request, reply);
      });
  publish_status_if_due(now(), true);
  if (!options_.drive_clock_externally) {
    tick_thread_ = std::thread([this] { tick_loop(); });
    status_thread_ = std::thread([this] { status_loop(); });
  }
}

DockingNode::~DockingNode() {
  {
    std::lock_guard lock(stop_mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (tick_thread_.joinable()) tick_thread_.join();
  if (status_thread_.joinable()) status_thread_.join();
  commands_server_.reset();  // no command callbacks into a half-destroyed node
}

double DockingNode::now() const {
  return options_.drive_clock_externally ? external_now_s_.load() : WallClockSeconds();
}

void DockingNode::step(double now_s) {
  if (!options_.drive_clock_externally) {
    throw std::logic_error("DockingNode::step: the node ticks on its own clock (drive_clock_externally is false)");
  }
  external_now_s_.store(now_s);
  tick(now_s);
  publish_status_if_due(now_s, false);
}

void DockingNode::tick(double now_s) {
  const docking::TickResult result = controller_.tick(now_s, &setpoint_);
  ticks_.fetch_add(1, std::memory_order_relaxed);
  if (result.phase_changed) {
    status_wake_.store(true, std::memory_order_relaxed);
    stop_cv_.notify_one();  // no lock needed to notify; the status thread publishes the change now
  }
  if (!result.wrote_setpoint) return;
  FillJointSetpoint(setpoint_, &setpoint_message_);
  if (setpoints_.write(setpoint_message_)) {
    setpoints_written_.fetch_add(1, std::memory_order_relaxed);
  } else {
    failed_writes_.fetch_add(1, std::memory_order_relaxed);
  }
}

void DockingNode::tick_loop() {
  if (options_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = options_.realtime_priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (error != 0 && log_) {
      log_(std::string("warning: SCHED_FIFO priority refused (") + std::strerror(error) +
           "); the tick runs on the default scheduler");
    }
  }
  const long period_ns = std::lround(1e9 / options_.rate_hz);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!stop_.load(std::memory_order_relaxed)) {
    next = add_ns(next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    if (stop_.load(std::memory_order_relaxed)) break;
    tick(WallClockSeconds());
    timespec end{};
    clock_gettime(CLOCK_MONOTONIC, &end);
    if (later(end, add_ns(next, period_ns))) {
      // A whole period late: count it and restart the schedule from now rather than bursting
      // ticks to catch up (a burst would send setpoints closer together than the rate).
      overruns_.fetch_add(1, std::memory_order_relaxed);
      next = end;
    }
  }
}

void DockingNode::status_loop() {
  std::unique_lock lock(stop_mutex_);
  while (!stop_) {
    lock.unlock();
    publish_status_if_due(WallClockSeconds(), false);
    lock.lock();
    stop_cv_.wait_for(lock, std::chrono::milliseconds(10), [this] {
      return stop_.load() || status_wake_.exchange(false, std::memory_order_relaxed);
    });
  }
}

void DockingNode::publish_status_if_due(double now_s, bool force) {
  const docking::StatusSnapshot status = controller_.status();
  const bool changed = status.changes != last_changes_;
  const bool periodic = options_.status_rate_hz > 0.0 && now_s >= next_status_s_;
  if (!(force || changed || periodic)) return;
  last_changes_ = status.changes;
  if (options_.status_rate_hz > 0.0) next_status_s_ = now_s + 1.0 / options_.status_rate_hz;
  ToDockingStatus(status, &status_message_);
  status_message_.stamp(ToStamp(now_s));
  status_message_.seq(++status_seq_);
  if (status_->write(status_message_)) {
    statuses_.fetch_add(1, std::memory_order_relaxed);
  } else {
    failed_writes_.fetch_add(1, std::memory_order_relaxed);
  }
}

void DockingNode::on_vehicle_state(const msg::AuvState& state) {
  vehicle_states_received_.fetch_add(1, std::memory_order_relaxed);
  ToVehicleStateSample(state, &vehicle_sample_);
  controller_.offer_vehicle_state(vehicle_sample_, now());
}

void DockingNode::on_joint_state(const sensor_msgs::msg::JointState& state) {
  joint_states_received_.fetch_add(1, std::memory_order_relaxed);
  const std::string error = joint_mapping_.map(state, &joint_sample_);
  if (!error.empty()) {
    bad_joint_states_.fetch_add(1, std::memory_order_relaxed);
    std::lock_guard lock(error_mutex_);
    last_joint_state_error_ = error;
    return;
  }
  controller_.offer_joint_state(joint_sample_, now());
}

void DockingNode::on_command(const msg::CommandRequest& request, msg::CommandReply& reply) {
  commands_.fetch_add(1, std::memory_order_relaxed);
  const double now_s = now();
  docking::CommandOutcome outcome;
  DockingCommand command;
  if (const std::string error = ToDockingCommand(request, &command); !error.empty()) {
    outcome = {false, "refused: " + error, controller_.status().phase};
  } else if (command.kind == DockingCommand::Kind::kStart) {
    try {
      outcome = controller_.start(*command.direction, now_s);
    } catch (const std::invalid_argument& e) {
      outcome = {false, std::string("refused: START ") + e.what(), controller_.status().phase};
    }
  } else if (command.kind == DockingCommand::Kind::kAbort) {
    outcome = controller_.abort(now_s);
  } else {
    outcome = controller_.reset(now_s);
  }
  if (!outcome.accepted && bad_joint_states_.load() > 0 && joint_states_received_.load() > 0) {
    // The controller saw no joint state because the wire refused them: say why.
    outcome.message += " (" + std::to_string(bad_joint_states_.load()) + " joint states refused; the last: " +
                       last_joint_state_error() + ")";
  }
  reply.accepted(outcome.accepted);
  reply.message(outcome.message);
  reply.phase(ToWire(outcome.phase));
}

DockingNodeCounters DockingNode::counters() const {
  DockingNodeCounters c;
  c.ticks = ticks_.load();
  c.setpoints = setpoints_written_.load();
  c.failed_writes = failed_writes_.load();
  c.overruns = overruns_.load();
  c.vehicle_states = vehicle_states_received_.load();
  c.joint_states = joint_states_received_.load();
  c.bad_joint_states = bad_joint_states_.load();
  c.statuses = statuses_.load();
  c.commands = commands_.load();
  return c;
}

std::string DockingNode::last_joint_state_error() const {
  std::lock_guard lock(error_mutex_);
  return last_joint_state_error_;
}

CommandClient::CommandClient(Participant& participant, std::uint64_t client_id)
    : client_(participant, client_id) {}

CommandResult CommandClient::send(std::uint8_t command, double heading_rad, double pitch_rad,
                                  std::chrono::nanoseconds timeout) {
  msg::CommandRequest request;
  request.command(command);
  request.heading_rad(heading_rad);
  request.pitch_rad(pitch_rad);
  msg::CommandReply reply;
  CommandResult result;
  result.call = client_.call(request, reply, timeout);
  if (result.call == CallStatus::kOk) {
    result.accepted = reply.accepted();
    result.message = reply.message();
    result.phase = reply.phase();
  }
  return result;
}

}  // namespace dockplan::transport
