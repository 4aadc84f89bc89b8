#pragma once
// The error every hardware configuration file (PID presets, scenarios) throws.

#include <stdexcept>

namespace dockplan::hardware {

/// A configuration file that cannot be used; what() names the file, the key and the value, e.g.
/// "hitl_lateral.yaml: sensor.rate_hz = -1: must be > 0".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dockplan::hardware
