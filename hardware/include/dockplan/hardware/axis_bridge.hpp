#pragma once
// The hardware bridge (docs/design.md "DDS interface"): setpoints from DDS → CommandGate → device
// write; device read → state on DDS. ArmBridge speaks rt/dockplan/joint_setpoint and
// rt/dockplan/joint_states (sensor_msgs layout); GantryBridge rt/dockplan/gantry_setpoint and
// rt/dockplan/gantry_state. Both are cycled by their owner: `dockplan bridge` from a timer,
// `dockplan sim` from the simulation clock.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "dockplan/hardware/axis_device.hpp"
#include "dockplan/hardware/command_gate.hpp"

namespace dockplan::transport {
class Participant;
}

namespace dockplan::hardware {

/// How a bridge runs; defaults in brackets.
struct BridgeOptions {
  GateOptions gate;            ///< validation and watchdog (watchdog 0.1 s)
  /// Added to the cycle time to stamp published states, s: the CLI passes system time − steady
  /// time so stamps are wall-clock while the watchdog runs on the steady clock [0].
  double stamp_offset_s = 0.0;
  /// Called (on the DDS listener thread) with the reason of every refused setpoint [none].
  std::function<void(const std::string&)> on_refused;
};

/// What a bridge has done so far.
struct BridgeCounters {
  std::uint64_t received = 0;       ///< setpoint samples taken off the wire
  std::uint64_t refused = 0;        ///< of those, refused by validation (never reached the device)
  std::uint64_t cycles = 0;         ///< cycles run
  std::uint64_t device_errors = 0;  ///< device read/write calls that failed
  std::uint64_t holds = 0;          ///< times the watchdog started a hold
  std::string last_refusal;         ///< why the last refused setpoint was refused
};

/// The DDS-free core: a device, its gate, and the newest valid setpoint handed over from the DDS
/// listener thread to the cycle thread.
class BridgeCore {
 public:
  BridgeCore(AxisDevice& device, BridgeOptions options);

  /// Configures (when unconfigured) and activates the device, and starts holding where it is.
  Result start(double now_s);
  /// Deactivates the device.
  Result stop();
  /// A setpoint off the wire (any thread): validated now; a refused one is counted, reported and
  /// dropped, a valid one replaces any not yet taken by a cycle.
  void offer(const AxisSetpoint& setpoint);
  /// One cycle: read the device, accept the newest valid setpoint (received at now_s), command,
  /// write. Returns the first failing device call's result.
  Result cycle(double now_s, double period_s);

  BridgeCounters counters() const;
  const AxisDevice& device() const { return device_; }
  /// The gate (read it from the cycle thread only).
  const CommandGate& gate() const { return gate_; }
  const BridgeOptions& options() const { return options_; }

 private:
  AxisDevice& device_;
  BridgeOptions options_;
  CommandGate gate_;
  mutable std::mutex mutex_;  // guards pending_, has_pending_, counters_
  AxisSetpoint pending_;
  bool has_pending_ = false;
  BridgeCounters counters_;
  AxisSetpoint scratch_;
};

/// The arm's bridge: names and limits from the device (ArmAxes of the URDF's chain).
class ArmBridge {
 public:
  /// Throws transport::TransportError when the topics cannot be created.
  ArmBridge(transport::Participant& participant, AxisDevice& device, BridgeOptions options = {});
  ~ArmBridge();
  Result start(double now_s) { return core_.start(now_s); }
  Result stop() { return core_.stop(); }
  /// A device cycle, then the measured state published on rt/dockplan/joint_states.
  Result cycle(double now_s, double period_s);
  BridgeCounters counters() const { return core_.counters(); }
  const BridgeCore& core() const { return core_; }

 private:
  struct Endpoints;
  BridgeCore core_;
  std::unique_ptr<Endpoints> endpoints_;
};

/// The gantry's bridge: axes x, y, z (GantryAxes).
class GantryBridge {
 public:
  GantryBridge(transport::Participant& participant, AxisDevice& device, BridgeOptions options = {});
  ~GantryBridge();
  Result start(double now_s) { return core_.start(now_s); }
  Result stop() { return core_.stop(); }
  /// A device cycle, then the measured state published on rt/dockplan/gantry_state.
  Result cycle(double now_s, double period_s);
  BridgeCounters counters() const { return core_.counters(); }
  const BridgeCore& core() const { return core_; }

 private:
  struct Endpoints;
  BridgeCore core_;
  std::unique_ptr<Endpoints> endpoints_;
};

}  // namespace dockplan::hardware
