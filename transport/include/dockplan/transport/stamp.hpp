#pragma once
// Message stamps (builtin_interfaces/Time, as ROS 2 uses them) and the clock they are read on:
// the system clock (CLOCK_REALTIME), seconds since the epoch, as ROS 2 nodes stamp their samples,
// so a vehicle's navigation, the bridge and the planner agree on one time base across processes.

#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace dockplan::transport {

/// Seconds on the system clock now.
double WallClockSeconds();

/// t (s since the epoch, >= 0) as a stamp: sec and nanosec in [0, 1e9).
builtin_interfaces::msg::Time ToStamp(double t_s);

/// A stamp as seconds. Does not check nanosec < 1e9: ValidStamp() does.
inline double FromStamp(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<double>(stamp.sec()) + 1e-9 * static_cast<double>(stamp.nanosec());
}

/// True when nanosec < 1e9 (the wire allows any uint32).
inline bool ValidStamp(const builtin_interfaces::msg::Time& stamp) {
  return stamp.nanosec() < 1'000'000'000u;
}

}  // namespace dockplan::transport
