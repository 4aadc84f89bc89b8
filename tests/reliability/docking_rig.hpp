#pragma once
// What the fault tests observe a docking service with: every docking status (the changes of
// phase and reason, and the newest one), and an in-process arm bridge on a loopback device that
// a thread cycles at a fixed rate, recording every cycle (time, hold, device position) and every
// setpoint it receives (sequence, writer, values). docs/design.md "DDS interface".

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "dockplan/hardware/axis_bridge.hpp"
#include "dockplan/hardware/loopback_device.hpp"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/stamp.hpp"
#include "dockplan/transport/topic.hpp"

namespace dockplan::testing {

/// Every docking status with a new (phase, reason), in order, and the newest status.
class StatusRecorder {
 public:
  explicit StatusRecorder(transport::Participant& participant)
      : reader_(participant, transport::topics::kDockingStatus, transport::qos::kStatus,
                [this](msg::DockingStatus& s, const eprosima::fastdds::dds::SampleInfo&) {
                  std::lock_guard lock(mutex_);
                  if (log_.empty() || log_.back().phase() != s.phase() || log_.back().reason() != s.reason()) {
                    log_.push_back(s);
                  }
                  latest_ = s;
                  ++count_;
                  changed_.notify_all();
                }) {}
  /// True once a status of this phase arrived among the log entries from `from` on.
  bool wait_for(std::uint8_t phase, std::chrono::seconds timeout, std::size_t from = 0) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return find(phase, from) != nullptr; });
  }
  /// The first entry of this phase from `from` on (a copy); phase 255 when there is none.
  msg::DockingStatus first(std::uint8_t phase, std::size_t from = 0) {
    std::lock_guard lock(mutex_);
    const msg::DockingStatus* s = find(phase, from);
    msg::DockingStatus out;
    out.phase(255);
    return s ? *s : out;
  }
  /// Waits until `count` more statuses arrived (the service's periodic status), true if they did.
  bool wait_statuses(std::uint64_t count, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    const std::uint64_t target = count_ + count;
    return changed_.wait_for(lock, timeout, [&] { return count_ >= target; });
  }
  std::size_t size() {
    std::lock_guard lock(mutex_);
    return log_.size();
  }
  std::vector<msg::DockingStatus> entries() {
    std::lock_guard lock(mutex_);
    return log_;
  }
  msg::DockingStatus latest() {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  std::string describe() {
    std::lock_guard lock(mutex_);
    std::string out;
    for (const auto& s : log_) out += transport::PhaseName(s.phase()) + " (" + s.reason() + "); ";
    return out;
  }

 private:
  const msg::DockingStatus* find(std::uint8_t phase, std::size_t from) const {
    for (std::size_t i = std::min(from, log_.size()); i < log_.size(); ++i) {
      if (log_[i].phase() == phase) return &log_[i];
    }
    return nullptr;
  }
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<msg::DockingStatus> log_;
  msg::DockingStatus latest_;
  std::uint64_t count_ = 0;
  transport::Reader<msg::DockingStatusPubSubType> reader_;  // last: its callback uses the rest
};

/// The reference arm's home (models/reference_5dof.preparation.yaml: slew 0, shoulder 80, elbow
/// -150, wrists 0 deg), rad.
inline std::vector<double> reference_home() {
  std::vector<double> q{0.0, 80.0, -150.0, 0.0, 0.0};
  for (double& x : q) x *= std::numbers::pi / 180.0;
  return q;
}

/// An arm bridge in this process on a loopback device (measured = commanded), cycled at rate_hz
/// by a thread of its own on the steady clock; states stamped in wall-clock time.
class CycledBridge {
 public:
  struct Cycle {
    double t_s;                 ///< the cycle's time, s since the bridge started
    bool holding;               ///< the gate held at this cycle
    double last_setpoint_s;     ///< when the gate accepted its last setpoint (NaN: none yet)
    std::uint64_t received;     ///< setpoints received so far
    std::vector<double> position;  ///< the device's measured position after the cycle
  };
  struct Received {
    double t_s;  ///< arrival, s since the bridge started
    std::uint64_t seq;
    double stamp_s;  ///< the setpoint's stamp: its tick on the controller's clock
    eprosima::fastrtps::rtps::GUID_t writer;
    std::vector<double> position, velocity, acceleration;
  };

  CycledBridge(transport::Participant& participant, const solver::KinematicChain& chain, double rate_hz,
               double watchdog_s)
      : axes_(hardware::ArmAxes(chain)),
        device_(axes_, loopback_options()),
        t0_(std::chrono::steady_clock::now()),
        bridge_(participant, device_, bridge_options(watchdog_s, t0_)),
        setpoints_(participant, transport::topics::kJointSetpoint, transport::qos::kStream,
                   [this](msg::JointSetpoint& sp, const eprosima::fastdds::dds::SampleInfo& info) {
                     std::lock_guard lock(mutex_);
                     received_.push_back({seconds(), sp.seq(), transport::FromStamp(sp.stamp()), info.sample_identity.writer_guid(), sp.position(),
                                          sp.velocity(), sp.acceleration()});
                   }),
        period_s_(1.0 / rate_hz) {
    if (!bridge_.start(0.0).ok()) throw std::runtime_error("loopback arm did not start");
    thread_ = std::thread([this] { run(); });
  }
  ~CycledBridge() {
    stop_ = true;
    thread_.join();
    bridge_.stop();
  }

  const std::vector<hardware::AxisSpec>& axes() const { return axes_; }
  double period_s() const { return period_s_; }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  hardware::BridgeCounters counters() const { return bridge_.counters(); }
  std::vector<Cycle> cycles() {
    std::lock_guard lock(mutex_);
    return cycles_;
  }
  std::vector<Received> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  /// Blocks until pred() holds or the timeout passes; true if it held. pred runs without the
  /// rig's lock (it may call cycles() and received()).
  static bool wait_until(const std::function<bool()>& pred, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  /// The newest cycle (a default one before the first).
  Cycle last_cycle() {
    std::lock_guard lock(mutex_);
    return cycles_.empty() ? Cycle{0.0, true, std::nan(""), 0, {}} : cycles_.back();
  }

 private:
  static hardware::LoopbackOptions loopback_options() {
    hardware::LoopbackOptions o;
    o.initial_position = reference_home();
    return o;
  }
  static hardware::BridgeOptions bridge_options(double watchdog_s, std::chrono::steady_clock::time_point t0) {
    hardware::BridgeOptions o;
    o.gate.watchdog_s = watchdog_s;
    o.stamp_offset_s = transport::WallClockSeconds() -
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return o;
  }
  void run() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(period_s_));
    auto next = t0_;
    double last = 0.0;
    while (!stop_) {
      next += period;
      std::this_thread::sleep_until(next);
      const double now = seconds();
      bridge_.cycle(now, now - last);
      last = now;
      Cycle c{now, bridge_.core().gate().holding(), bridge_.core().gate().last_setpoint_s(),
              bridge_.counters().received, device_.position()};
      std::lock_guard lock(mutex_);
      cycles_.push_back(std::move(c));
    }
  }

  std::vector<hardware::AxisSpec> axes_;
  hardware::LoopbackDevice device_;
  std::chrono::steady_clock::time_point t0_;
  hardware::ArmBridge bridge_;
  std::mutex mutex_;
  std::vector<Cycle> cycles_;
  std::vector<Received> received_;
  transport::Reader<msg::JointSetpointPubSubType> setpoints_;
  double period_s_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace dockplan::testing
