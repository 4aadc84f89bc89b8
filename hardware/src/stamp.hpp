#pragma once
// Seconds (double) ↔ builtin_interfaces/Time, as ROS 2 stamps are: whole seconds and nanoseconds.

#include <cmath>
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace dockplan::hardware::internal {

inline builtin_interfaces::msg::Time ToStamp(double seconds) {
  double whole = std::floor(seconds);
  auto nanos = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  if (nanos >= 1000000000) whole += 1.0, nanos -= 1000000000;
  builtin_interfaces::msg::Time stamp;
  stamp.sec(static_cast<std::int32_t>(whole));
  stamp.nanosec(static_cast<std::uint32_t>(nanos));
  return stamp;
}

inline double FromStamp(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<double>(stamp.sec()) + 1e-9 * static_cast<double>(stamp.nanosec());
}

}  // namespace dockplan::hardware::internal
