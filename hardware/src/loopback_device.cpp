#include "dockplan/hardware/loopback_device.hpp"

#include <algorithm>
#include <stdexcept>

namespace dockplan::hardware {

LoopbackDevice::LoopbackDevice(std::vector<AxisSpec> axes, LoopbackOptions options)
    : AxisDevice(std::move(axes)), options_(std::move(options)) {
  if (options_.initial_position.empty()) {
    for (const auto& a : this->axes()) options_.initial_position.push_back(std::clamp(0.0, a.lower, a.upper));
  }
  if (static_cast<int>(options_.initial_position.size()) != size()) {
    throw std::invalid_argument("LoopbackDevice: initial_position has " +
                                std::to_string(options_.initial_position.size()) + " values for " +
                                std::to_string(size()) + " axes");
  }
  for (int i = 0; i < size(); ++i) {
    const AxisSpec& a = this->axes()[static_cast<std::size_t>(i)];
    const double q = options_.initial_position[static_cast<std::size_t>(i)];
    if (!(q >= a.lower && q <= a.upper)) {
      throw std::invalid_argument("LoopbackDevice: initial_position of '" + a.name + "' = " +
                                  std::to_string(q) + ": outside its limits");
    }
  }
}

Result LoopbackDevice::on_configure() {
  echoed_position_ = options_.initial_position;
  echoed_velocity_.assign(echoed_position_.size(), 0.0);
  return on_read(0.0, 0.0);
}

Result LoopbackDevice::on_read(double, double) {
  if (options_.lose_feedback) return Result::Ok();
  for (std::size_t i = 0; i < echoed_position_.size(); ++i) {
    position_state_[i] = echoed_position_[i] + options_.position_offset;
    velocity_state_[i] = echoed_velocity_[i];
  }
  return Result::Ok();
}

Result LoopbackDevice::on_write(double, double) {
  echoed_position_ = position_command_;
  echoed_velocity_ = velocity_command_;
  ++writes_;
  return Result::Ok();
}

}  // namespace dockplan::hardware
