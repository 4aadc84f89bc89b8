#include "dockplan/solver/motion/motion_input.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace dockplan::solver {
namespace {

MotionResult fail(std::string* message, std::string text) {
  if (message != nullptr) *message = std::move(text);
  return MotionResult::kInvalidInput;
}

std::string label(const MotionLimits& limits, std::string_view field, int i) {
  return fmt::format("{}[{}] ({})", field, i,
                limits.names()[static_cast<std::size_t>(i)].c_str());
}

MotionResult check_size(const MotionLimits& limits, const JointVector& values,
                        std::string_view field, std::string* message) {
  if (values.size() == limits.dof()) return MotionResult::kOk;
  return fail(message, fmt::format("{} has {} values, the chain has {} joints", field,
                              static_cast<int>(values.size()), limits.dof()));
}

// A moving joint must still be able to stop inside its limits, or every plan leaves them.
MotionResult check_braking(const MotionLimits& limits, const MotionInput& input,
                           std::string* message) {
  if (input.v0.size() == 0) return MotionResult::kOk;
  for (int i = 0; i < limits.dof(); ++i) {
    const double v = input.v0[i];
    const double stop = input.q0[i] + v * std::abs(v) / (2.0 * limits.acceleration()[i]);
    if (stop >= limits.lower()[i] && stop <= limits.upper()[i]) continue;
    return fail(message, fmt::format("{} = {:g} {}/s: braking at {:g} {}/s^2 from q0 = {:g} stops at {:g} {}, "
                                "outside the position limits [{:g}, {:g}] {}",
                                label(limits, "v0", i).c_str(), v, limits.unit(i),
                                limits.acceleration()[i], limits.unit(i), input.q0[i], stop,
                                limits.unit(i), limits.lower()[i], limits.upper()[i], limits.unit(i)));
  }
  return MotionResult::kOk;
}

}  // namespace

std::string_view to_string(MotionResult result) {
  switch (result) {
    case MotionResult::kOk: return "ok";
    case MotionResult::kInvalidInput: return "invalid_input";
    case MotionResult::kSolverFailed: return "solver_failed";
    case MotionResult::kNoInterception: return "no_interception";
    case MotionResult::kNoClearMotion: return "no_clear_motion";
  }
  return "unknown";
}

namespace {

[[noreturn]] void refuse(const std::string& what) { throw std::invalid_argument(what); }

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// "limits.velocity[2] (elbow) = -1 rad/s"
std::string entry(std::string_view field, int i, const std::vector<std::string>& names, double x,
                  const std::string& unit) {
  return "limits." + std::string(field) + "[" + std::to_string(i) + "] (" +
         names[static_cast<std::size_t>(i)] + ") = " + number(x) + " " + unit;
}

void check_count(std::string_view field, std::size_t count, int dof) {
  if (count == static_cast<std::size_t>(dof)) return;
  refuse("limits." + std::string(field) + " has " + std::to_string(count) +
         " entries, limits.lower has " + std::to_string(dof));
}

// velocity, acceleration, jerk: finite and > 0.
void check_rates(std::string_view field, const JointVector& values,
                 const std::vector<std::string>& names, const std::vector<bool>& prismatic,
                 const char* per) {
  for (int i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i]) && values[i] > 0.0) continue;
    const std::string unit = std::string(prismatic[static_cast<std::size_t>(i)] ? "m" : "rad") + per;
    refuse(entry(field, i, names, values[i], unit) + ": must be finite and > 0");
  }
}

}  // namespace

MotionLimits::MotionLimits(JointVector lower, JointVector upper, JointVector velocity,
                           JointVector acceleration, std::vector<std::string> names,
                           std::vector<bool> prismatic, JointVector jerk)
    : lower_(std::move(lower)), upper_(std::move(upper)), velocity_(std::move(velocity)),
      acceleration_(std::move(acceleration)), jerk_(std::move(jerk)), names_(std::move(names)),
      prismatic_(std::move(prismatic)) {
  const int n = dof();
  check_count("upper", static_cast<std::size_t>(upper_.size()), n);
  check_count("velocity", static_cast<std::size_t>(velocity_.size()), n);
  check_count("acceleration", static_cast<std::size_t>(acceleration_.size()), n);
  check_count("names", names_.size(), n);
  check_count("prismatic", prismatic_.size(), n);
  if (jerk_.size() != 0) check_count("jerk", static_cast<std::size_t>(jerk_.size()), n);
  for (int i = 0; i < n; ++i) {
    const std::string unit = this->unit(i);
    const double lo = lower_[i], hi = upper_[i];
    if (std::isnan(lo) || lo == std::numeric_limits<double>::infinity()) {
      refuse(entry("lower", i, names_, lo, unit) + ": must be a number below +inf");
    }
    if (std::isnan(hi) || hi == -std::numeric_limits<double>::infinity()) {
      refuse(entry("upper", i, names_, hi, unit) + ": must be a number above -inf");
    }
    if (lo > hi) {
      refuse(entry("lower", i, names_, lo, unit) + " is above limits.upper[" + std::to_string(i) +
             "] = " + number(hi) + " " + unit);
    }
  }
  check_rates("velocity", velocity_, names_, prismatic_, "/s");
  check_rates("acceleration", acceleration_, names_, prismatic_, "/s^2");
  check_rates("jerk", jerk_, names_, prismatic_, "/s^3");
}

MotionLimits MotionLimits::FromChain(const KinematicChain& chain) {
  std::vector<std::string> names;
  std::vector<bool> prismatic;
  for (const Joint& j : chain.joints()) {
    names.push_back(j.name);
    prismatic.push_back(j.is_prismatic());
  }
  return MotionLimits(chain.lower_limits(), chain.upper_limits(), chain.velocity_limits(),
                      chain.acceleration_limits(), std::move(names), std::move(prismatic));
}

MotionLimits MotionLimits::WithJerk(JointVector jerk) const {
  return MotionLimits(lower_, upper_, velocity_, acceleration_, names_, prismatic_, std::move(jerk));
}

const char* MotionLimits::unit(int i) const {
  return prismatic_[static_cast<std::size_t>(i)] ? "m" : "rad";
}

MotionResult validate_state(const MotionLimits& limits, const JointVector& values,
                            std::string_view field, char kind, std::string* message) {
  if (check_size(limits, values, field, message) != MotionResult::kOk) {
    return MotionResult::kInvalidInput;
  }
  for (int i = 0; i < limits.dof(); ++i) {
    const double x = values[i];
    if (!std::isfinite(x)) {
      return fail(message, fmt::format("{} = {:g}: must be finite", label(limits, field, i).c_str(), x));
    }
    if (kind == 'q' && (x < limits.lower()[i] || x > limits.upper()[i])) {
      return fail(message, fmt::format("{} = {:g} {} is outside the position limits [{:g}, {:g}] {}",
                                  label(limits, field, i).c_str(), x, limits.unit(i),
                                  limits.lower()[i], limits.upper()[i], limits.unit(i)));
    }
    if (kind == 'v' && std::abs(x) > limits.velocity()[i]) {
      return fail(message, fmt::format("{} = {:g} {}/s exceeds the velocity limit {:g} {}/s",
                                  label(limits, field, i).c_str(), x, limits.unit(i),
                                  limits.velocity()[i], limits.unit(i)));
    }
  }
  return MotionResult::kOk;
}

MotionResult validate(const MotionLimits& limits, const MotionInput& input, std::string* message) {
  if (validate_state(limits, input.q0, "q0", 'q', message) != MotionResult::kOk ||
      validate_state(limits, input.qf, "qf", 'q', message) != MotionResult::kOk) {
    return MotionResult::kInvalidInput;
  }
  if (input.v0.size() != 0 &&
      validate_state(limits, input.v0, "v0", 'v', message) != MotionResult::kOk) {
    return MotionResult::kInvalidInput;
  }
  if (input.vf.size() != 0 &&
      validate_state(limits, input.vf, "vf", 'v', message) != MotionResult::kOk) {
    return MotionResult::kInvalidInput;
  }
  return check_braking(limits, input, message);
}

}  // namespace dockplan::solver
