// The one table of the docking phase machine. Every transition is a row with its reason; a command
// without a row is refused by name, a condition without one is ignored.

#include "dockplan/planner/docking/docking_phase.hpp"

#include <array>

namespace dockplan::planner::docking {
namespace {

using P = Phase;
using E = PhaseEvent;
using K = TransitionKind;

// clang-format off
constexpr std::array kTable = {
  // commands
  PhaseTransition{P::kIdle,        E::kStart, K::kTransition, P::kPreparation, "START: preparing the arm for the requested approach"},
  PhaseTransition{P::kPreparation, E::kAbort, K::kTransition, P::kFallback,    "ABORT by the operator during PREPARATION"},
  PhaseTransition{P::kServoing,    E::kAbort, K::kTransition, P::kFallback,    "ABORT by the operator during SERVOING"},
  PhaseTransition{P::kDocking,     E::kAbort, K::kTransition, P::kFallback,    "ABORT by the operator during DOCKING"},
  PhaseTransition{P::kDocked,      E::kAbort, K::kTransition, P::kFallback,    "ABORT by the operator when DOCKED: releasing"},
  PhaseTransition{P::kFallback,    E::kReset, K::kTransition, P::kIdle,        "RESET after FALLBACK"},
  PhaseTransition{P::kDocked,      E::kReset, K::kTransition, P::kIdle,        "RESET after DOCKED"},
  PhaseTransition{P::kIdle,        E::kReset, K::kTransition, P::kIdle,        "RESET while IDLE: nothing to reset"},
  PhaseTransition{P::kIdle,        E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN: the planner is stopping"},
  PhaseTransition{P::kPreparation, E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN during PREPARATION"},
  PhaseTransition{P::kServoing,    E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN during SERVOING"},
  PhaseTransition{P::kDocking,     E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN during DOCKING"},
  PhaseTransition{P::kDocked,      E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN when DOCKED"},
  PhaseTransition{P::kFallback,    E::kShutdown, K::kTransition, P::kShutdown, "SHUTDOWN during FALLBACK"},
  // refused commands with a reason more telling than the default
  PhaseTransition{P::kPreparation, E::kStart, K::kRefused, P::kPreparation, "refused: START while PREPARATION: a docking is in progress (ABORT first)"},
  PhaseTransition{P::kServoing,    E::kStart, K::kRefused, P::kServoing,    "refused: START while SERVOING: a docking is in progress (ABORT first)"},
  PhaseTransition{P::kDocking,     E::kStart, K::kRefused, P::kDocking,     "refused: START while DOCKING: a docking is in progress (ABORT first)"},
  PhaseTransition{P::kDocked,      E::kStart, K::kRefused, P::kDocked,      "refused: START while DOCKED: RESET first"},
  PhaseTransition{P::kFallback,    E::kStart, K::kRefused, P::kFallback,    "refused: START while FALLBACK: RESET first"},
  PhaseTransition{P::kPreparation, E::kReset, K::kRefused, P::kPreparation, "refused: RESET while PREPARATION: ABORT first"},
  PhaseTransition{P::kServoing,    E::kReset, K::kRefused, P::kServoing,    "refused: RESET while SERVOING: ABORT first"},
  PhaseTransition{P::kDocking,     E::kReset, K::kRefused, P::kDocking,     "refused: RESET while DOCKING: ABORT first"},
  PhaseTransition{P::kIdle,        E::kAbort, K::kRefused, P::kIdle,        "refused: ABORT while IDLE: no docking in progress"},
  PhaseTransition{P::kFallback,    E::kAbort, K::kRefused, P::kFallback,    "refused: ABORT while FALLBACK: already falling back"},
  // conditions
  PhaseTransition{P::kPreparation, E::kPreparationDone,       K::kTransition, P::kServoing, "preparation done: at the nominal docking pose, servoing"},
  PhaseTransition{P::kPreparation, E::kPreparationFailed,     K::kTransition, P::kFallback, "no preparation motion to the nominal docking pose"},
  PhaseTransition{P::kServoing,    E::kCaptureConditionsHeld, K::kTransition, P::kDocking,  "capture conditions held: vehicle within capture range, tracking within tolerance"},
  PhaseTransition{P::kDocking,     E::kGrasped,               K::kTransition, P::kDocked,   "grasped: the gripper closed on the vehicle"},
  PhaseTransition{P::kServoing,    E::kVehicleLeftRegion,     K::kTransition, P::kFallback, "vehicle left the guaranteed region Q"},
  PhaseTransition{P::kDocking,     E::kVehicleLeftRegion,     K::kTransition, P::kFallback, "vehicle left the guaranteed region Q while grasping"},
  PhaseTransition{P::kServoing,    E::kLateralSpeedExceeded,  K::kTransition, P::kFallback, "lateral speed exceeds m(P)"},
  PhaseTransition{P::kDocking,     E::kLateralSpeedExceeded,  K::kTransition, P::kFallback, "lateral speed exceeds m(P) while grasping"},
  PhaseTransition{P::kServoing,    E::kVehicleStateStale,     K::kTransition, P::kFallback, "vehicle state stale"},
  PhaseTransition{P::kDocking,     E::kVehicleStateStale,     K::kTransition, P::kFallback, "vehicle state stale while grasping"},
  PhaseTransition{P::kPreparation, E::kJointStatesStale,      K::kTransition, P::kFallback, "joint states stale during PREPARATION"},
  PhaseTransition{P::kServoing,    E::kJointStatesStale,      K::kTransition, P::kFallback, "joint states stale"},
  PhaseTransition{P::kDocking,     E::kJointStatesStale,      K::kTransition, P::kFallback, "joint states stale while grasping"},
  PhaseTransition{P::kServoing,    E::kNoDockingPose,         K::kTransition, P::kFallback, "no docking pose on the predicted path"},
  PhaseTransition{P::kDocking,     E::kNoDockingPose,         K::kTransition, P::kFallback, "no docking pose on the predicted path while grasping"},
  PhaseTransition{P::kServoing,    E::kTrackingErrorExceeded, K::kTransition, P::kFallback, "tracking error exceeds its bound"},
  PhaseTransition{P::kDocking,     E::kTrackingErrorExceeded, K::kTransition, P::kFallback, "tracking error exceeds its bound while grasping"},
  PhaseTransition{P::kPreparation, E::kInternalError,         K::kTransition, P::kFallback, "internal error in the control tick"},
  PhaseTransition{P::kServoing,    E::kInternalError,         K::kTransition, P::kFallback, "internal error in the control tick"},
  PhaseTransition{P::kDocking,     E::kInternalError,         K::kTransition, P::kFallback, "internal error in the control tick"},
};
// clang-format on

// "refused: <EVENT> while <PHASE>" for every (phase, command) pair without a row, built once at
// compile time so next_phase() never allocates.
constexpr std::array<std::string_view, 7> kPhaseNames = {
    "IDLE", "PREPARATION", "SERVOING", "DOCKING", "DOCKED", "FALLBACK", "SHUTDOWN"};
constexpr std::array<std::string_view, kPhaseEventCount> kEventNames = {
    "START", "ABORT", "RESET", "SHUTDOWN", "PREPARATION_DONE", "PREPARATION_FAILED",
    "CAPTURE_CONDITIONS_HELD", "GRASPED", "VEHICLE_LEFT_REGION", "LATERAL_SPEED_EXCEEDED",
    "VEHICLE_STATE_STALE", "JOINT_STATES_STALE", "NO_DOCKING_POSE", "TRACKING_ERROR_EXCEEDED",
    "INTERNAL_ERROR"};

struct RefusalText {
  std::array<std::array<std::array<char, 64>, 4>, 7> text{};
  constexpr RefusalText() {
    for (std::size_t p = 0; p < kPhaseNames.size(); ++p) {
      for (std::size_t e = 0; e < 4; ++e) {
        std::size_t k = 0;
        for (std::string_view part : {std::string_view("refused: "), kEventNames[e],
                                      std::string_view(" while "), kPhaseNames[p]}) {
          for (char c : part) text[p][e][k++] = c;
        }
      }
    }
  }
};
constexpr RefusalText kRefusals;

}  // namespace

std::string_view to_string(Phase phase) {
  const auto k = static_cast<std::size_t>(phase);
  return k < kPhaseNames.size() ? kPhaseNames[k] : "UNKNOWN";
}

std::string_view to_string(PhaseEvent event) {
  const auto k = static_cast<std::size_t>(event);
  return k < kEventNames.size() ? kEventNames[k] : "UNKNOWN";
}

bool is_command(PhaseEvent event) {
  return event == E::kStart || event == E::kAbort || event == E::kReset || event == E::kShutdown;
}

bool is_active(Phase phase) {
  return phase == P::kPreparation || phase == P::kServoing || phase == P::kDocking;
}

std::span<const PhaseTransition> phase_table() { return kTable; }

PhaseTransition next_phase(Phase from, PhaseEvent event) {
  for (const PhaseTransition& row : kTable) {
    if (row.from == from && row.event == event) return row;
  }
  if (is_command(event)) {
    const auto& text = kRefusals.text[static_cast<std::size_t>(from)][static_cast<std::size_t>(event)];
    return {from, event, K::kRefused, from, std::string_view(text.data())};
  }
  return {from, event, K::kIgnored, from, {}};
}

}  // namespace dockplan::planner::docking
