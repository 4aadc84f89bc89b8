#include "dockplan/transport/docking_conversions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dockplan/msg/DockingStatus.h"
#include "dockplan/transport/stamp.hpp"

namespace dockplan::transport {

namespace docking = planner::docking;

void ToVehicleStateSample(const msg::AuvState& state, docking::VehicleStateSample* sample) {
  sample->stamp_s = ValidStamp(state.stamp()) ? FromStamp(state.stamp())
                                              : std::numeric_limits<double>::quiet_NaN();
  sample->source = state.source();
  const auto& p = state.pose().position();
  const auto& q = state.pose().orientation();
  sample->p_DV = Eigen::Vector3d(p.x(), p.y(), p.z());
  sample->q_DV = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  const auto& v = state.velocity().linear();
  const auto& w = state.velocity().angular();
  sample->v_DV_mps = Eigen::Vector3d(v.x(), v.y(), v.z());
  sample->omega_rps = Eigen::Vector3d(w.x(), w.y(), w.z());
  sample->covariance = state.covariance();
  sample->has_velocity = state.has_velocity();
}

void ToAuvState(const docking::VehicleStateSample& sample, msg::AuvState* state) {
  state->stamp(ToStamp(sample.stamp_s));
  state->source(sample.source);
  auto& p = state->pose().position();
  p.x(sample.p_DV.x());
  p.y(sample.p_DV.y());
  p.z(sample.p_DV.z());
  auto& q = state->pose().orientation();
  q.w(sample.q_DV.w());
  q.x(sample.q_DV.x());
  q.y(sample.q_DV.y());
  q.z(sample.q_DV.z());
  auto& v = state->velocity().linear();
  v.x(sample.v_DV_mps.x());
  v.y(sample.v_DV_mps.y());
  v.z(sample.v_DV_mps.z());
  auto& w = state->velocity().angular();
  w.x(sample.omega_rps.x());
  w.y(sample.omega_rps.y());
  w.z(sample.omega_rps.z());
  state->covariance(sample.covariance);
  state->has_velocity(sample.has_velocity);
}

JointStateMapping::JointStateMapping(std::vector<std::string> chain_names)
    : names_(std::move(chain_names)) {}

std::string JointStateMapping::map(const sensor_msgs::msg::JointState& state,
                                   docking::JointStateSample* sample) {
  const auto& names = state.name();
  if (state.position().size() != names.size()) {
    return "position: " + std::to_string(state.position().size()) + " values for " +
           std::to_string(names.size()) + " names";
  }
  if (!state.velocity().empty() && state.velocity().size() != names.size()) {
    return "velocity: " + std::to_string(state.velocity().size()) + " values for " +
           std::to_string(names.size()) + " names (0 or one per name)";
  }
  if (!ValidStamp(state.header().stamp())) {
    return "header.stamp.nanosec = " + std::to_string(state.header().stamp().nanosec()) +
           ": must be < 1e9";
  }
  if (names != last_order_) {  // a new name order: map it once, then reuse
    index_.assign(names.size(), -1);
    std::vector<int> seen(names_.size(), 0);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto it = std::find(names_.begin(), names_.end(), names[k]);
      if (it == names_.end()) continue;
      const auto i = static_cast<std::size_t>(it - names_.begin());
      if (++seen[i] > 1) return "name: joint '" + names[k] + "' appears twice";
      index_[k] = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (seen[i] == 0) {
        index_.clear();
        last_order_.clear();
        return "name: joint '" + names_[i] + "' of the planner's model is missing (the message names " +
               std::to_string(names.size()) + " joints" + (names.empty() ? "" : ", the first '" + names[0] + "'") +
               "): do the bridge and the planner use the same URDF?";
      }
    }
    last_order_ = names;
  }
  const auto dof = static_cast<Eigen::Index>(names_.size());
  sample->stamp_s = FromStamp(state.header().stamp());
  sample->q.resize(dof);
  sample->qd.resize(state.velocity().empty() ? 0 : dof);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (index_[k] < 0) continue;
    sample->q[index_[k]] = state.position()[k];
    if (!state.velocity().empty()) sample->qd[index_[k]] = state.velocity()[k];
  }
  return "";
}

std::string ToDockingCommand(const msg::CommandRequest& request, DockingCommand* command) {
  namespace C = msg::CommandRequest_Constants;
  command->direction.reset();
  switch (request.command()) {
    case C::START:
      try {
        command->direction.emplace(request.heading_rad(), request.pitch_rad());
      } catch (const std::invalid_argument& e) {
        return std::string("START ") + e.what();
      }
      command->kind = DockingCommand::Kind::kStart;
      return "";
    case C::ABORT: command->kind = DockingCommand::Kind::kAbort; return "";
    case C::RESET: command->kind = DockingCommand::Kind::kReset; return "";
    default:
      return "command = " + std::to_string(request.command()) + ": not START (1), ABORT (2) or RESET (3)";
  }
}

void PrepareJointSetpoint(const std::vector<std::string>& names, msg::JointSetpoint* message) {
  message->names(names);
  message->position().assign(names.size(), 0.0);
  message->velocity().assign(names.size(), 0.0);
  message->acceleration().assign(names.size(), 0.0);
}

void FillJointSetpoint(const docking::Setpoint& setpoint, msg::JointSetpoint* message) {
  message->stamp(ToStamp(setpoint.stamp_s));
  message->seq(setpoint.seq);
  const auto n = std::min<std::size_t>(message->position().size(), static_cast<std::size_t>(setpoint.q.size()));
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    message->position()[i] = setpoint.q[k];
    message->velocity()[i] = setpoint.qd[k];
    message->acceleration()[i] = setpoint.qdd[k];
  }
}

std::uint8_t ToWire(docking::Phase phase) { return static_cast<std::uint8_t>(phase); }

std::string PhaseName(std::uint8_t phase) {
  namespace C = msg::DockingStatus_Constants;
  switch (phase) {
    case C::IDLE: return "IDLE";
    case C::PREPARATION: return "PREPARATION";
    case C::SERVOING: return "SERVOING";
    case C::DOCKING: return "DOCKING";
    case C::DOCKED: return "DOCKED";
    case C::FALLBACK: return "FALLBACK";
    case C::SHUTDOWN: return "SHUTDOWN";
    default: return "UNKNOWN(" + std::to_string(phase) + ")";
  }
}

void ToDockingStatus(const docking::StatusSnapshot& status, msg::DockingStatus* message) {
  message->phase(ToWire(status.phase));
  if (status.last_rejection.empty()) {
    message->reason(status.reason);
  } else {  // an operator sees why samples are refused, not only how many
    message->reason(status.reason + "; " + std::to_string(status.rejected_samples) +
                    " AuvState samples rejected, the last: " + status.last_rejection);
  }
  message->tracking_error_m(status.tracking_error_m);
  message->in_guaranteed_region(status.in_guaranteed_region);
  message->heading_rad(status.heading_rad);
  message->pitch_rad(status.pitch_rad);
  message->lateral_speed_mps(status.lateral_speed_mps);
  message->metric_mps(status.metric_mps);
  message->time_to_capture_s(status.time_to_capture_s);
  message->rejected_samples(status.rejected_samples);
}

}  // namespace dockplan::transport
