#pragma once
// The docking phases as an explicit state machine (docs/design.md "Docking phases"):
// one table, in docking_phase.cpp, maps (phase, event) to the next phase and the reason.

#include <span>
#include <string_view>

namespace dockplan::planner::docking {

/// The phases; the numbers are DockingStatus_Constants in idl/dockplan/msg/DockingStatus.idl.
enum class Phase {
  kIdle = 0,         ///< no docking in progress
  kPreparation = 1,  ///< moving to the nominal docking pose
  kServoing = 2,     ///< tracking the predicted docking pose
  kDocking = 3,      ///< grasping
  kDocked = 4,
  kFallback = 5,     ///< holding, then retreating to the preparation pose
  kShutdown = 6,     ///< the planner is stopping; terminal
};
std::string_view to_string(Phase phase);  ///< "IDLE", "PREPARATION", ...

/// What can happen: operator commands, and conditions the controller detects.
enum class PhaseEvent {
  // commands
  kStart,
  kAbort,
  kReset,
  kShutdown,
  // conditions
  kPreparationDone,
  kPreparationFailed,
  kCaptureConditionsHeld,
  kGrasped,
  kVehicleLeftRegion,
  kLateralSpeedExceeded,
  kVehicleStateStale,
  kJointStatesStale,
  kNoDockingPose,
  kTrackingErrorExceeded,
  kInternalError,
};
inline constexpr int kPhaseEventCount = 15;
std::string_view to_string(PhaseEvent event);  ///< "START", "PREPARATION_DONE", ...
/// Commands answer accepted or refused; conditions that do not apply in a phase are ignored.
bool is_command(PhaseEvent event);

/// What the table says about an event in a phase.
enum class TransitionKind {
  kTransition,  ///< the phase changes (or, for a command, is accepted and stays)
  kRefused,     ///< a command that is not allowed in this phase
  kIgnored,     ///< a condition that does not apply in this phase
};

/// One row of the table. reason is static text: "refused: START while SERVOING" and the like for
/// refused commands, why the phase was entered for transitions.
struct PhaseTransition {
  Phase from;
  PhaseEvent event;
  TransitionKind kind;
  Phase to;
  std::string_view reason;
};

/// The row for (phase, event): the explicit one of the table; a command without a row is refused
/// ("refused: <EVENT> while <PHASE>"), a condition without one ignored (phase unchanged).
PhaseTransition next_phase(Phase from, PhaseEvent event);

/// Every explicit row (for tests and documentation).
std::span<const PhaseTransition> phase_table();

/// PREPARATION, SERVOING and DOCKING: the phases a condition can end in FALLBACK.
bool is_active(Phase phase);

}  // namespace dockplan::planner::docking
