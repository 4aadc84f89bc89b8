#pragma once
// Between the setpoint stream and a device: every setpoint is validated (names, sizes, NaN,
// limits) before the device can see it, and when the stream stops the watchdog holds the device,
// decelerating within its acceleration limits (an instant stop faults real drives).

#include <cstdint>
#include <string>
#include <vector>

#include "dockplan/hardware/axis_device.hpp"

namespace dockplan::hardware {

/// A setpoint for some axes, by name, as it came off the wire (velocity and acceleration may be
/// empty: then 0 and unchecked).
struct AxisSetpoint {
  std::vector<std::string> names;
  std::vector<double> position;      ///< rad (m)
  std::vector<double> velocity;      ///< rad/s (m/s)
  std::vector<double> acceleration;  ///< rad/s² (m/s²)
};

/// How the gate treats the stream; defaults in brackets.
struct GateOptions {
  /// No valid setpoint for this long → hold, s (> 0) [0.1, MoveIt Servo's incoming_command_timeout].
  double watchdog_s = 0.1;
  /// Between setpoints, advance the commanded position by the setpoint's velocity (a first-order
  /// hold, smooth when the device cycles faster than the setpoints come); false holds the last
  /// position (zero-order hold) [true].
  bool extrapolate = true;
  /// Slack on the limit checks, in the axis's units, for setpoints computed exactly at a limit [1e-9].
  double limit_tolerance = 1e-9;
};

/// Validation, the last valid setpoint, and the watchdog hold. Not thread-safe.
class CommandGate {
 public:
  /// Throws std::invalid_argument for watchdog_s <= 0 or a negative tolerance.
  CommandGate(std::vector<AxisSpec> axes, GateOptions options = {});

  /// "" when setpoint is valid, then *ordered holds it in axis order (velocity and acceleration
  /// filled); else why not, naming the field, the axis and the value. A setpoint must name every
  /// axis exactly once; positions within [lower, upper], |velocity| <= max_velocity,
  /// |acceleration| <= max_acceleration, all finite.
  std::string validate(const AxisSetpoint& setpoint, AxisSetpoint* ordered) const;

  /// Starts holding at position (the device's measured state, on activation), at rest.
  void reset(const std::vector<double>& position, double now_s);
  /// A valid setpoint (axis order, from validate()) received at now_s.
  void accept(const AxisSetpoint& ordered, double now_s);
  /// The command for the cycle at now_s, period_s after the previous one.
  void command(double now_s, double period_s, std::vector<double>* position, std::vector<double>* velocity);

  /// True once the watchdog expired (or before the first setpoint) until the next setpoint.
  bool holding() const { return holding_; }
  /// When the current hold began (the cycle that noticed the silence), s; NaN while streaming.
  double hold_started_s() const { return hold_started_s_; }
  /// When the last valid setpoint was accepted, s; NaN before the first.
  double last_setpoint_s() const { return last_setpoint_s_; }
  const GateOptions& options() const { return options_; }

 private:
  std::vector<AxisSpec> axes_;
  GateOptions options_;
  AxisSetpoint last_;              // the last valid setpoint
  std::vector<double> position_;   // the command of the previous cycle
  std::vector<double> velocity_;
  double last_setpoint_s_;
  double hold_started_s_;
  bool holding_ = true;
};

}  // namespace dockplan::hardware
