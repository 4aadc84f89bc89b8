#pragma once
// What a device call answers (ros2_control's return_type / CallbackReturn, with the reason kept):
// a code a caller can branch on and a message a person can read.

#include <string>
#include <string_view>

namespace dockplan::hardware {

/// Outcome of a device call.
enum class ResultCode {
  kOk,              ///< done
  kWrongState,      ///< the call is not allowed in the device's lifecycle state (nothing changed)
  kInvalidCommand,  ///< a command value is NaN/Inf or the wrong size (nothing was sent)
  kError,           ///< the device failed (driver, time going backwards, ...)
};
std::string_view to_string(ResultCode code);

/// A code with the message that explains it ("" when kOk).
struct Result {
  ResultCode code = ResultCode::kOk;
  std::string message;

  bool ok() const { return code == ResultCode::kOk; }
  static Result Ok() { return {}; }
  static Result Fail(ResultCode code, std::string message) { return {code, std::move(message)}; }
};

/// Lifecycle states, as ros2_control's hardware components have them (FINALIZED is destruction).
enum class LifecycleState {
  kUnconfigured,  ///< constructed; nothing is read or written
  kInactive,      ///< configured: states can be read, commands are not sent
  kActive,        ///< commands are sent to the hardware
};
std::string_view to_string(LifecycleState state);

}  // namespace dockplan::hardware
