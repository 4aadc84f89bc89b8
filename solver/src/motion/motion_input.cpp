#include "dockplan/solver/motion/motion_input.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace dockplan::solver {
namespace {

std::string format(const char* pattern, auto... values) {
  char buffer[320];
  std::snprintf(buffer, sizeof buffer, pattern, values...);
  return buffer;
}

MotionResult fail(std::string* message, std::string text) {
  if (message != nullptr) *message = std::move(text);
  return MotionResult::kInvalidInput;
}

std::string label(const MotionLimits& limits, std::string_view field, int i) {
  return format("%.*s[%d] (%s)", static_cast<int>(field.size()), field.data(), i,
                limits.names[static_cast<std::size_t>(i)].c_str());
}

MotionResult check_size(const MotionLimits& limits, const JointVector& values,
                        std::string_view field, std::string* message) {
  if (values.size() == limits.dof()) return MotionResult::kOk;
  return fail(message, format("%.*s has %d values, the chain has %d joints",
                              static_cast<int>(field.size()), field.data(),
                              static_cast<int>(values.size()), limits.dof()));
}

// A moving joint must still be able to stop inside its limits, or every plan leaves them.
MotionResult check_braking(const MotionLimits& limits, const MotionInput& input,
                           std::string* message) {
  if (input.v0.size() == 0) return MotionResult::kOk;
  for (int i = 0; i < limits.dof(); ++i) {
    const double v = input.v0[i];
    const double stop = input.q0[i] + v * std::abs(v) / (2.0 * limits.acceleration[i]);
    if (stop >= limits.lower[i] && stop <= limits.upper[i]) continue;
    return fail(message, format("%s = %g %s/s: braking at %g %s/s^2 from q0 = %g stops at %g %s, "
                                "outside the position limits [%g, %g] %s",
                                label(limits, "v0", i).c_str(), v, limits.unit(i),
                                limits.acceleration[i], limits.unit(i), input.q0[i], stop,
                                limits.unit(i), limits.lower[i], limits.upper[i], limits.unit(i)));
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

MotionLimits MotionLimits::FromChain(const KinematicChain& chain) {
  chain.require_acceleration_limits("joint motion (its profiles and transcriptions)");
  MotionLimits limits;
  limits.lower = chain.lower_limits();
  limits.upper = chain.upper_limits();
  limits.velocity = chain.velocity_limits();
  limits.acceleration = chain.acceleration_limits();
  for (const Joint& j : chain.joints()) {
    limits.names.push_back(j.name);
    limits.prismatic.push_back(j.is_prismatic());
  }
  return limits;
}

const char* MotionLimits::unit(int i) const {
  return prismatic[static_cast<std::size_t>(i)] ? "m" : "rad";
}

MotionResult validate_state(const MotionLimits& limits, const JointVector& values,
                            std::string_view field, char kind, std::string* message) {
  if (check_size(limits, values, field, message) != MotionResult::kOk) {
    return MotionResult::kInvalidInput;
  }
  for (int i = 0; i < limits.dof(); ++i) {
    const double x = values[i];
    if (!std::isfinite(x)) {
      return fail(message, format("%s = %g: must be finite", label(limits, field, i).c_str(), x));
    }
    if (kind == 'q' && (x < limits.lower[i] || x > limits.upper[i])) {
      return fail(message, format("%s = %g %s is outside the position limits [%g, %g] %s",
                                  label(limits, field, i).c_str(), x, limits.unit(i),
                                  limits.lower[i], limits.upper[i], limits.unit(i)));
    }
    if (kind == 'v' && std::abs(x) > limits.velocity[i]) {
      return fail(message, format("%s = %g %s/s exceeds the velocity limit %g %s/s",
                                  label(limits, field, i).c_str(), x, limits.unit(i),
                                  limits.velocity[i], limits.unit(i)));
    }
  }
  return MotionResult::kOk;
}

MotionResult validate(const MotionLimits& limits, const MotionInput& input, std::string* message) {
  if (limits.jerk.size() != 0) {
    if (limits.jerk.size() != limits.dof()) {
      return fail(message, format("limits.jerk has %d values, the chain has %d joints",
                                  static_cast<int>(limits.jerk.size()), limits.dof()));
    }
    for (int i = 0; i < limits.dof(); ++i) {
      if (std::isfinite(limits.jerk[i]) && limits.jerk[i] > 0.0) continue;
      return fail(message, format("%s = %g %s/s^3: must be finite and > 0",
                                  label(limits, "limits.jerk", i).c_str(), limits.jerk[i],
                                  limits.unit(i)));
    }
  }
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
