#include "dockplan/transport/stamp.hpp"

#include <chrono>
#include <cmath>

namespace dockplan::transport {

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

builtin_interfaces::msg::Time ToStamp(double t_s) {
  builtin_interfaces::msg::Time stamp;
  if (!(t_s >= 0.0)) return stamp;  // NaN or negative: the epoch, never an invalid nanosec
  double whole = std::floor(t_s);
  auto nanos = static_cast<std::int64_t>(std::llround((t_s - whole) * 1e9));
  if (nanos >= 1'000'000'000) {
    whole += 1.0;
    nanos -= 1'000'000'000;
  }
  stamp.sec(static_cast<std::int32_t>(whole));
  stamp.nanosec(static_cast<std::uint32_t>(nanos));
  return stamp;
}

}  // namespace dockplan::transport
