// The phase table: every transition and every refused command, by name.

#include "dockplan/planner/docking/docking_phase.hpp"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace dockplan::planner::docking {
namespace {

using P = Phase;
using E = PhaseEvent;

constexpr P kPhases[] = {P::kIdle, P::kPreparation, P::kServoing, P::kDocking,
                         P::kDocked, P::kFallback, P::kShutdown};

void expect_transition(P from, E event, P to, const std::string& reason) {
  const PhaseTransition t = next_phase(from, event);
  EXPECT_EQ(t.kind, TransitionKind::kTransition) << to_string(from) << " " << to_string(event);
  EXPECT_EQ(t.to, to) << to_string(from) << " " << to_string(event) << " -> " << to_string(t.to);
  EXPECT_EQ(std::string(t.reason), reason);
}

void expect_refused(P from, E event, const std::string& reason) {
  const PhaseTransition t = next_phase(from, event);
  EXPECT_EQ(t.kind, TransitionKind::kRefused) << to_string(from) << " " << to_string(event);
  EXPECT_EQ(t.to, from);
  EXPECT_EQ(std::string(t.reason), reason);
}

TEST(PhaseTable, NumbersMatchTheDockingStatusIdl) {
  EXPECT_EQ(static_cast<int>(P::kIdle), 0);
  EXPECT_EQ(static_cast<int>(P::kPreparation), 1);
  EXPECT_EQ(static_cast<int>(P::kServoing), 2);
  EXPECT_EQ(static_cast<int>(P::kDocking), 3);
  EXPECT_EQ(static_cast<int>(P::kDocked), 4);
  EXPECT_EQ(static_cast<int>(P::kFallback), 5);
  EXPECT_EQ(static_cast<int>(P::kShutdown), 6);
  EXPECT_EQ(to_string(P::kServoing), "SERVOING");
  EXPECT_EQ(to_string(E::kLateralSpeedExceeded), "LATERAL_SPEED_EXCEEDED");
}

TEST(PhaseTable, TheDockingSequence) {
  expect_transition(P::kIdle, E::kStart, P::kPreparation, "START: preparing the arm for the requested approach");
  expect_transition(P::kPreparation, E::kPreparationDone, P::kServoing, "preparation done: at the nominal docking pose, servoing");
  expect_transition(P::kServoing, E::kCaptureConditionsHeld, P::kDocking, "capture conditions held: vehicle within capture range, tracking within tolerance");
  expect_transition(P::kDocking, E::kGrasped, P::kDocked, "grasped: the gripper closed on the vehicle");
}

TEST(PhaseTable, FallbackFromEveryActivePhase) {
  expect_transition(P::kPreparation, E::kPreparationFailed, P::kFallback, "no preparation motion to the nominal docking pose");
  expect_transition(P::kPreparation, E::kJointStatesStale, P::kFallback, "joint states stale during PREPARATION");
  expect_transition(P::kPreparation, E::kInternalError, P::kFallback, "internal error in the control tick");
  expect_transition(P::kServoing, E::kVehicleLeftRegion, P::kFallback, "vehicle left the guaranteed region Q");
  expect_transition(P::kServoing, E::kLateralSpeedExceeded, P::kFallback, "lateral speed exceeds m(P)");
  expect_transition(P::kServoing, E::kVehicleStateStale, P::kFallback, "vehicle state stale");
  expect_transition(P::kServoing, E::kJointStatesStale, P::kFallback, "joint states stale");
  expect_transition(P::kServoing, E::kNoDockingPose, P::kFallback, "no docking pose on the predicted path");
  expect_transition(P::kServoing, E::kTrackingErrorExceeded, P::kFallback, "tracking error exceeds its bound");
  expect_transition(P::kServoing, E::kInternalError, P::kFallback, "internal error in the control tick");
  expect_transition(P::kDocking, E::kVehicleLeftRegion, P::kFallback, "vehicle left the guaranteed region Q while grasping");
  expect_transition(P::kDocking, E::kLateralSpeedExceeded, P::kFallback, "lateral speed exceeds m(P) while grasping");
  expect_transition(P::kDocking, E::kVehicleStateStale, P::kFallback, "vehicle state stale while grasping");
  expect_transition(P::kDocking, E::kJointStatesStale, P::kFallback, "joint states stale while grasping");
  expect_transition(P::kDocking, E::kNoDockingPose, P::kFallback, "no docking pose on the predicted path while grasping");
  expect_transition(P::kDocking, E::kTrackingErrorExceeded, P::kFallback, "tracking error exceeds its bound while grasping");
  expect_transition(P::kDocking, E::kInternalError, P::kFallback, "internal error in the control tick");
}

TEST(PhaseTable, Commands) {
  expect_transition(P::kPreparation, E::kAbort, P::kFallback, "ABORT by the operator during PREPARATION");
  expect_transition(P::kServoing, E::kAbort, P::kFallback, "ABORT by the operator during SERVOING");
  expect_transition(P::kDocking, E::kAbort, P::kFallback, "ABORT by the operator during DOCKING");
  expect_transition(P::kDocked, E::kAbort, P::kFallback, "ABORT by the operator when DOCKED: releasing");
  expect_transition(P::kFallback, E::kReset, P::kIdle, "RESET after FALLBACK");
  expect_transition(P::kDocked, E::kReset, P::kIdle, "RESET after DOCKED");
  expect_transition(P::kIdle, E::kReset, P::kIdle, "RESET while IDLE: nothing to reset");
  for (P p : {P::kIdle, P::kPreparation, P::kServoing, P::kDocking, P::kDocked, P::kFallback}) {
    EXPECT_EQ(next_phase(p, E::kShutdown).to, P::kShutdown) << to_string(p);
  }
}

TEST(PhaseTable, RefusedCommandsByName) {
  expect_refused(P::kPreparation, E::kStart, "refused: START while PREPARATION: a docking is in progress (ABORT first)");
  expect_refused(P::kServoing, E::kStart, "refused: START while SERVOING: a docking is in progress (ABORT first)");
  expect_refused(P::kDocking, E::kStart, "refused: START while DOCKING: a docking is in progress (ABORT first)");
  expect_refused(P::kDocked, E::kStart, "refused: START while DOCKED: RESET first");
  expect_refused(P::kFallback, E::kStart, "refused: START while FALLBACK: RESET first");
  expect_refused(P::kPreparation, E::kReset, "refused: RESET while PREPARATION: ABORT first");
  expect_refused(P::kServoing, E::kReset, "refused: RESET while SERVOING: ABORT first");
  expect_refused(P::kDocking, E::kReset, "refused: RESET while DOCKING: ABORT first");
  expect_refused(P::kIdle, E::kAbort, "refused: ABORT while IDLE: no docking in progress");
  expect_refused(P::kFallback, E::kAbort, "refused: ABORT while FALLBACK: already falling back");
  // SHUTDOWN is terminal: every command refused by the generated rule.
  expect_refused(P::kShutdown, E::kStart, "refused: START while SHUTDOWN");
  expect_refused(P::kShutdown, E::kAbort, "refused: ABORT while SHUTDOWN");
  expect_refused(P::kShutdown, E::kReset, "refused: RESET while SHUTDOWN");
  expect_refused(P::kShutdown, E::kShutdown, "refused: SHUTDOWN while SHUTDOWN");
}

// Every (phase, event) pair has a defined answer: a command is accepted or refused with a reason
// starting "refused: ", a condition moves only an active phase, and only to FALLBACK or the next
// phase of the docking sequence.
TEST(PhaseTable, EveryPairIsDefined) {
  int transitions = 0;
  for (P p : kPhases) {
    for (int e = 0; e < kPhaseEventCount; ++e) {
      const E event = static_cast<E>(e);
      const PhaseTransition t = next_phase(p, event);
      EXPECT_FALSE(t.reason.empty() && t.kind != TransitionKind::kIgnored);
      if (is_command(event)) {
        EXPECT_NE(t.kind, TransitionKind::kIgnored);
        if (t.kind == TransitionKind::kRefused) {
          EXPECT_EQ(t.reason.substr(0, 9), "refused: ");
        }
      } else if (t.kind == TransitionKind::kTransition) {
        EXPECT_TRUE(is_active(p)) << to_string(p) << " " << to_string(event);
      } else {
        EXPECT_EQ(t.to, p);
      }
      transitions += t.kind == TransitionKind::kTransition ? 1 : 0;
    }
  }
  int table_transitions = 0;
  std::set<std::pair<int, int>> seen;
  for (const PhaseTransition& row : phase_table()) {
    EXPECT_TRUE(seen.insert({static_cast<int>(row.from), static_cast<int>(row.event)}).second)
        << "duplicate row " << to_string(row.from) << " " << to_string(row.event);
    table_transitions += row.kind == TransitionKind::kTransition ? 1 : 0;
  }
  EXPECT_EQ(transitions, table_transitions);
  EXPECT_EQ(transitions, 14 + 20);  // 14 command transitions, 20 condition transitions
}

}  // namespace
}  // namespace dockplan::planner::docking
