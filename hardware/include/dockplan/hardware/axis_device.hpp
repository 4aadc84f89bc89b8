#pragma once
// The device seam a real driver fills (ros2_control's hardware component, reduced to what the
// bridge needs): a set of named axes with position and velocity command and state interfaces, and
// the lifecycle configure → activate → read/write → deactivate, every call answering a Result.

#include <string>
#include <vector>

#include "dockplan/hardware/device_result.hpp"

namespace dockplan::solver {
class KinematicChain;
}

namespace dockplan::hardware {

/// One axis of a device and its limits. Positions in rad (m for linear axes), velocities in
/// rad/s (m/s), accelerations in rad/s² (m/s²); lower <= upper, velocity and acceleration > 0.
struct AxisSpec {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  double max_velocity = 0.0;
  double max_acceleration = 0.0;
};

/// The arm's axes: the chain's movable joints, named and limited as the URDF and its
/// joint_limits.yaml say.
std::vector<AxisSpec> ArmAxes(const solver::KinematicChain& chain);

/// A device with named axes. The base class owns the lifecycle and the interface buffers;
/// a driver implements the on_* hooks. Calls out of order are refused with kWrongState and change
/// nothing; activate() and deactivate() in the state they lead to are no-ops that answer kOk.
/// Not thread-safe: one thread (the bridge's cycle) drives a device.
class AxisDevice {
 public:
  /// Throws std::invalid_argument when an axis violates AxisSpec's invariants or names repeat.
  explicit AxisDevice(std::vector<AxisSpec> axes);
  virtual ~AxisDevice() = default;
  AxisDevice(const AxisDevice&) = delete;
  AxisDevice& operator=(const AxisDevice&) = delete;

  /// Unconfigured → inactive; the states are readable afterwards (on_configure fills them).
  Result configure();
  /// Inactive → active. The command is set to the measured state (velocity 0) first, so a stale
  /// command from before a deactivation never makes the hardware jump.
  Result activate();
  /// Active → inactive: commands stop (the driver holds or brakes).
  Result deactivate();
  /// Refreshes the state interfaces; time_s is the device clock (s, never decreasing), period_s the
  /// time since the previous read. Allowed when inactive or active.
  Result read(double time_s, double period_s);
  /// Sends the command interfaces; allowed when active. A NaN/Inf command is refused with
  /// kInvalidCommand and not sent.
  Result write(double time_s, double period_s);

  LifecycleState lifecycle_state() const { return state_; }
  const std::vector<AxisSpec>& axes() const { return axes_; }
  int size() const { return static_cast<int>(axes_.size()); }
  /// The axis called name, or -1.
  int index_of(const std::string& name) const;

  /// State interfaces (axis order), valid after configure().
  const std::vector<double>& position() const { return position_state_; }
  const std::vector<double>& velocity() const { return velocity_state_; }
  /// Command interfaces (axis order): what the next write() sends.
  std::vector<double>& position_command() { return position_command_; }
  std::vector<double>& velocity_command() { return velocity_command_; }
  const std::vector<double>& position_command() const { return position_command_; }
  const std::vector<double>& velocity_command() const { return velocity_command_; }

 protected:
  virtual Result on_configure() = 0;
  virtual Result on_activate() { return Result::Ok(); }
  virtual Result on_deactivate() { return Result::Ok(); }
  virtual Result on_read(double time_s, double period_s) = 0;
  virtual Result on_write(double time_s, double period_s) = 0;

  std::vector<double> position_state_;
  std::vector<double> velocity_state_;
  std::vector<double> position_command_;
  std::vector<double> velocity_command_;

 private:
  Result refuse(const char* call) const;

  std::vector<AxisSpec> axes_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
};

}  // namespace dockplan::hardware
