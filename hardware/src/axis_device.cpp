#include "dockplan/hardware/axis_device.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::hardware {

std::vector<AxisSpec> ArmAxes(const solver::KinematicChain& chain) {
  chain.require_acceleration_limits("the arm's device (its setpoint gate)");
  std::vector<AxisSpec> axes;
  for (const auto& joint : chain.joints()) {
    axes.push_back({joint.name, joint.limits.lower, joint.limits.upper, joint.limits.velocity,
                    joint.limits.acceleration});
  }
  return axes;
}

AxisDevice::AxisDevice(std::vector<AxisSpec> axes) : axes_(std::move(axes)) {
  if (axes_.empty()) throw std::invalid_argument("AxisDevice: no axes");
  std::set<std::string> names;
  for (const auto& a : axes_) {
    if (a.name.empty() || !names.insert(a.name).second) {
      throw std::invalid_argument("AxisDevice: axis name '" + a.name + "' is empty or repeated");
    }
    if (!(a.lower <= a.upper) || !(a.max_velocity > 0.0) || !(a.max_acceleration > 0.0) ||
        !std::isfinite(a.max_velocity) || !std::isfinite(a.max_acceleration)) {
      throw std::invalid_argument("AxisDevice: axis '" + a.name +
                                  "' needs lower <= upper and finite velocity and acceleration > 0");
    }
  }
  const std::size_t n = axes_.size();
  position_state_.assign(n, 0.0);
  velocity_state_.assign(n, 0.0);
  position_command_.assign(n, 0.0);
  velocity_command_.assign(n, 0.0);
}

int AxisDevice::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (axes_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Result AxisDevice::refuse(const char* call) const {
  return Result::Fail(ResultCode::kWrongState,
                      std::string(call) + "() refused: the device is " + std::string(to_string(state_)));
}

Result AxisDevice::configure() {
  if (state_ != LifecycleState::kUnconfigured) return refuse("configure");
  Result result = on_configure();
  if (result.ok()) state_ = LifecycleState::kInactive;
  return result;
}

Result AxisDevice::activate() {
  if (state_ == LifecycleState::kActive) return Result::Ok();
  if (state_ != LifecycleState::kInactive) return refuse("activate");
  position_command_ = position_state_;
  velocity_command_.assign(axes_.size(), 0.0);
  Result result = on_activate();
  if (result.ok()) state_ = LifecycleState::kActive;
  return result;
}

Result AxisDevice::deactivate() {
  if (state_ == LifecycleState::kInactive) return Result::Ok();
  if (state_ != LifecycleState::kActive) return refuse("deactivate");
  Result result = on_deactivate();
  if (result.ok()) state_ = LifecycleState::kInactive;
  return result;
}

Result AxisDevice::read(double time_s, double period_s) {
  if (state_ == LifecycleState::kUnconfigured) return refuse("read");
  if (!std::isfinite(time_s) || !(period_s >= 0.0)) {
    return Result::Fail(ResultCode::kError, "read(): time " + std::to_string(time_s) + " s, period " +
                                                std::to_string(period_s) + " s: must be finite and >= 0");
  }
  return on_read(time_s, period_s);
}

Result AxisDevice::write(double time_s, double period_s) {
  if (state_ != LifecycleState::kActive) return refuse("write");
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (position_command_.size() != axes_.size() || velocity_command_.size() != axes_.size()) {
      return Result::Fail(ResultCode::kInvalidCommand, "write(): command size differs from the axis count");
    }
    if (!std::isfinite(position_command_[i]) || !std::isfinite(velocity_command_[i])) {
      return Result::Fail(ResultCode::kInvalidCommand,
                          "write(): command of axis '" + axes_[i].name + "' is not finite");
    }
  }
  return on_write(time_s, period_s);
}

}  // namespace dockplan::hardware
