#pragma once
// The one place docking messages (IDL) and the controller's planner types meet: AuvState →
// VehicleStateSample, sensor_msgs JointState → JointStateSample (by joint name), Setpoint →
// JointSetpoint, StatusSnapshot → DockingStatus, and the command service's request and reply.
// Range checks of the values are the controller's (StateIntake); this checks what only the wire
// can get wrong (sequence sizes, names, the stamp's nanosec).

#include <optional>
#include <string>
#include <vector>

#include "dockplan/msg/AuvState.h"
#include "dockplan/msg/CommandReply.h"
#include "dockplan/msg/CommandRequest.h"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "sensor_msgs/msg/JointState.h"

namespace dockplan::transport {

/// AuvState → sample, field by field. A stamp whose nanosec is out of range becomes a NaN stamp,
/// which the controller's intake rejects and counts like any other bad sample (one count, one
/// place).
void ToVehicleStateSample(const msg::AuvState& state, planner::docking::VehicleStateSample* sample);
/// Sample → AuvState (for publishers of vehicle states: simulators, tests).
void ToAuvState(const planner::docking::VehicleStateSample& sample, msg::AuvState* state);

/// Maps a JointState's joints onto a chain's order by name. Joints the chain does not have (a
/// gripper's fingers, say) are ignored; every chain joint must be present once.
class JointStateMapping {
 public:
  explicit JointStateMapping(std::vector<std::string> chain_names);

  /// Fills sample (positions, velocities when given, stamp) and returns "", or returns why the
  /// message cannot be used, naming the field and the value ("name: joint 'elbow' is missing").
  std::string map(const sensor_msgs::msg::JointState& state,
                  planner::docking::JointStateSample* sample);

  const std::vector<std::string>& chain_names() const { return names_; }

 private:
  std::vector<std::string> names_;
  std::vector<int> index_;  // index_[k]: the chain joint of the message's k-th name, -1 unknown
  std::vector<std::string> last_order_;  // the message name order index_ was computed for
};

/// What a CommandRequest asks of the controller.
struct DockingCommand {
  enum class Kind { kStart, kAbort, kReset };
  Kind kind = Kind::kAbort;
  /// START's approach direction (heading_rad, pitch_rad); empty for ABORT and RESET.
  std::optional<solver::ApproachDirection> direction;
};

/// CommandRequest → command: "" with *command set, or why the request cannot be carried out,
/// naming the field and the value: a command byte that is not START, ABORT or RESET, or a START
/// whose heading_rad / pitch_rad ApproachDirection refuses (non-finite, |heading| > 2π,
/// |pitch| >= π/2). The one check of a command request.
std::string ToDockingCommand(const msg::CommandRequest& request, DockingCommand* command);

/// Prepares a setpoint message for a chain: names set and sequences sized once, so that
/// FillJointSetpoint() copies values only (no allocation on the control thread).
void PrepareJointSetpoint(const std::vector<std::string>& names, msg::JointSetpoint* message);
/// Copies setpoint into a message prepared for the same chain.
void FillJointSetpoint(const planner::docking::Setpoint& setpoint, msg::JointSetpoint* message);

/// Status → message (model_sha256 is the caller's: the analysis's provenance). Once a vehicle
/// state has been rejected, the reason also names the count and the last rejection.
void ToDockingStatus(const planner::docking::StatusSnapshot& status, msg::DockingStatus* message);

std::uint8_t ToWire(planner::docking::Phase phase);
/// The phase's name as operators read it ("SERVOING"); "UNKNOWN(n)" for a byte no phase has.
std::string PhaseName(std::uint8_t phase);

}  // namespace dockplan::transport
