#include "dockplan/hardware/device_result.hpp"

namespace dockplan::hardware {

std::string_view to_string(ResultCode code) {
  switch (code) {
    case ResultCode::kOk: return "ok";
    case ResultCode::kWrongState: return "wrong_state";
    case ResultCode::kInvalidCommand: return "invalid_command";
    case ResultCode::kError: return "error";
  }
  return "unknown";
}

std::string_view to_string(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured: return "unconfigured";
    case LifecycleState::kInactive: return "inactive";
    case LifecycleState::kActive: return "active";
  }
  return "unknown";
}

}  // namespace dockplan::hardware
