#include "dockplan/hardware/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace dockplan::hardware {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string describe(const char* field, const std::string& axis, double value, const char* why) {
  char text[256];
  std::snprintf(text, sizeof text, "%s of '%s' = %.9g: %s", field, axis.c_str(), value, why);
  return text;
}

}  // namespace

CommandGate::CommandGate(std::vector<AxisSpec> axes, GateOptions options)
    : axes_(std::move(axes)), options_(options), last_setpoint_s_(kNaN), hold_started_s_(kNaN) {
  if (!(options_.watchdog_s > 0.0)) throw std::invalid_argument("watchdog = " + std::to_string(options_.watchdog_s) + " s: must be > 0");
  if (!(options_.limit_tolerance >= 0.0)) throw std::invalid_argument("limit_tolerance must be >= 0");
  position_.assign(axes_.size(), 0.0);
  velocity_.assign(axes_.size(), 0.0);
}

std::string CommandGate::validate(const AxisSetpoint& sp, AxisSetpoint* ordered) const {
  const std::size_t n = sp.names.size();
  if (sp.position.size() != n) {
    return "position has " + std::to_string(sp.position.size()) + " values for " + std::to_string(n) + " names";
  }
  if (!sp.velocity.empty() && sp.velocity.size() != n) {
    return "velocity has " + std::to_string(sp.velocity.size()) + " values for " + std::to_string(n) + " names";
  }
  if (!sp.acceleration.empty() && sp.acceleration.size() != n) {
    return "acceleration has " + std::to_string(sp.acceleration.size()) + " values for " + std::to_string(n) + " names";
  }
  ordered->names.clear();
  ordered->position.assign(axes_.size(), kNaN);
  ordered->velocity.assign(axes_.size(), 0.0);
  ordered->acceleration.assign(axes_.size(), 0.0);
  std::vector<bool> seen(axes_.size(), false);
  const double tol = options_.limit_tolerance;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& name = sp.names[k];
    std::size_t i = 0;
    while (i < axes_.size() && axes_[i].name != name) ++i;
    if (i == axes_.size()) {
      std::string known;
      for (const auto& a : axes_) known += (known.empty() ? "" : ", ") + a.name;
      return "unknown name '" + name + "' (known: " + known + ")";
    }
    if (seen[i]) return "name '" + name + "' appears twice";
    seen[i] = true;
    const AxisSpec& a = axes_[i];
    const double q = sp.position[k];
    const double v = sp.velocity.empty() ? 0.0 : sp.velocity[k];
    const double acc = sp.acceleration.empty() ? 0.0 : sp.acceleration[k];
    if (!std::isfinite(q)) return describe("position", name, q, "not finite");
    if (!std::isfinite(v)) return describe("velocity", name, v, "not finite");
    if (!std::isfinite(acc)) return describe("acceleration", name, acc, "not finite");
    if (q < a.lower - tol || q > a.upper + tol) return describe("position", name, q, "beyond the position limits");
    if (std::abs(v) > a.max_velocity + tol) return describe("velocity", name, v, "beyond the velocity limit");
    if (std::abs(acc) > a.max_acceleration + tol) {
      return describe("acceleration", name, acc, "beyond the acceleration limit");
    }
    ordered->position[i] = q;
    ordered->velocity[i] = v;
    ordered->acceleration[i] = acc;
  }
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (!seen[i]) return "axis '" + axes_[i].name + "' is missing";
  }
  for (const auto& a : axes_) ordered->names.push_back(a.name);
  return "";
}

void CommandGate::reset(const std::vector<double>& position, double now_s) {
  position_ = position;
  velocity_.assign(axes_.size(), 0.0);
  holding_ = true;
  hold_started_s_ = now_s;
  last_setpoint_s_ = kNaN;
}

void CommandGate::accept(const AxisSetpoint& ordered, double now_s) {
  last_ = ordered;
  last_setpoint_s_ = now_s;
  holding_ = false;
  hold_started_s_ = kNaN;
}

void CommandGate::command(double now_s, double period_s, std::vector<double>* position, std::vector<double>* velocity) {
  if (!holding_ && now_s - last_setpoint_s_ > options_.watchdog_s) {
    holding_ = true;
    hold_started_s_ = now_s;
  }
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const AxisSpec& a = axes_[i];
    if (!holding_) {
      const double age = options_.extrapolate ? now_s - last_setpoint_s_ : 0.0;
      position_[i] = last_.position[i] + last_.velocity[i] * age;
      velocity_[i] = last_.velocity[i];
    } else {
      // Decelerate from the last command at the axis's acceleration limit, then stand still.
      const double dv = a.max_acceleration * period_s;
      const double v_next = velocity_[i] > 0.0 ? std::max(0.0, velocity_[i] - dv) : std::min(0.0, velocity_[i] + dv);
      position_[i] += 0.5 * (velocity_[i] + v_next) * period_s;
      velocity_[i] = v_next;
    }
    if (position_[i] < a.lower || position_[i] > a.upper) {
      position_[i] = std::clamp(position_[i], a.lower, a.upper);
      velocity_[i] = 0.0;
    }
  }
  *position = position_;
  *velocity = velocity_;
}

}  // namespace dockplan::hardware
