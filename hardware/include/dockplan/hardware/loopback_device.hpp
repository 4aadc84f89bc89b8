#pragma once
// The loopback "mock" device, as ros2_control's mock components: every command written comes back
// as the state at the next read. For testing a bridge or a controller without hardware.

#include <cstdint>
#include <vector>

#include "dockplan/hardware/axis_device.hpp"

namespace dockplan::hardware {

/// How the loopback device deviates from a perfect echo; defaults in brackets.
struct LoopbackOptions {
  /// Added to every echoed position, rad (m): ros2_control mock's
  /// position_state_following_offset, to see that a consumer uses states, not its commands [0].
  double position_offset = 0.0;
  /// Lost feedback: the states freeze at their values when this is set (reads still succeed), as
  /// a disconnected encoder bus looks to a driver that does not notice [false].
  bool lose_feedback = false;
  /// Start positions (axis order); empty: every axis at 0 clamped into its limits [empty].
  std::vector<double> initial_position;
};

/// Echoes commands as states. Also counts what reached it, so tests can check what a bridge sent.
class LoopbackDevice : public AxisDevice {
 public:
  /// Throws std::invalid_argument for a wrong-sized or out-of-limit initial_position.
  LoopbackDevice(std::vector<AxisSpec> axes, LoopbackOptions options = {});

  LoopbackOptions& options() { return options_; }
  /// Successful writes since construction.
  std::uint64_t writes() const { return writes_; }

 protected:
  Result on_configure() override;
  Result on_read(double time_s, double period_s) override;
  Result on_write(double time_s, double period_s) override;

 private:
  LoopbackOptions options_;
  std::vector<double> echoed_position_;
  std::vector<double> echoed_velocity_;
  std::uint64_t writes_ = 0;
};

}  // namespace dockplan::hardware
