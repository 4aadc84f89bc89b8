#pragma once
// What every joint-motion planner takes: the limits of a chain and a request from one joint state
// to another, validated with errors that name the field, the joint and the value.

#include <string>
#include <string_view>
#include <vector>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

/// Result codes of the joint-motion planners (Ruckig style: real-time paths return a code, never
/// throw). Negative values are failures.
enum class MotionResult {
  kOk = 0,                ///< a trajectory was produced and it keeps every limit
  kInvalidInput = -1,     ///< the request is malformed or infeasible (message names the field)
  kSolverFailed = -2,     ///< Ipopt stopped without a verified solution
  kNoInterception = -3,   ///< no docking pose can be reached before the vehicle passes it
  kNoClearMotion = -4,    ///< no collision-free motion found and no fallback configured
};
std::string_view to_string(MotionResult result);

/// Position, velocity and acceleration (and optionally jerk) limits of a chain's joints, with
/// names for messages. Units per joint: rad, rad/s, rad/s², rad/s³ (m, m/s, m/s², m/s³ for
/// prismatic joints). Validated at construction, so an invalid value cannot exist: every planner
/// may index any field by joint without checking.
class MotionLimits {
 public:
  /// Throws std::invalid_argument naming the field, the joint (index and name) and the value
  /// unless: velocity, acceleration, names and prismatic have lower's size and jerk that size or
  /// none; no value is NaN; lower <= upper, lower < +inf and upper > -inf (infinite limits are a
  /// continuous joint's); velocity, acceleration and jerk are finite and > 0.
  MotionLimits(JointVector lower, JointVector upper, JointVector velocity, JointVector acceleration,
               std::vector<std::string> names, std::vector<bool> prismatic, JointVector jerk = {});
  /// The chain's limits (its joint_limits.yaml accelerations included), without jerk limits.
  static MotionLimits FromChain(const KinematicChain& chain);
  /// A copy with these jerk limits (empty: none), validated as the constructor does.
  MotionLimits WithJerk(JointVector jerk) const;

  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  const JointVector& velocity() const { return velocity_; }
  const JointVector& acceleration() const { return acceleration_; }
  /// Jerk limits [empty: none]. When set, only TimeOptimalMotion's condensed formulation plans
  /// with them (piecewise-linear accelerations).
  const JointVector& jerk() const { return jerk_; }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<bool>& prismatic() const { return prismatic_; }
  int dof() const { return static_cast<int>(lower_.size()); }
  /// "rad" or "m", for messages about joint i.
  const char* unit(int i) const;

 private:
  JointVector lower_;
  JointVector upper_;
  JointVector velocity_;
  JointVector acceleration_;
  JointVector jerk_;
  std::vector<std::string> names_;
  std::vector<bool> prismatic_;
};

/// A joint-space request: from (q0, v0) to (qf, vf). Sizes must equal the chain's dof().
struct MotionInput {
  JointVector q0;  ///< initial positions, rad (m)
  JointVector v0;  ///< initial velocities, rad/s (m/s); empty means zero
  JointVector qf;  ///< target positions, rad (m)
  JointVector vf;  ///< target velocities, rad/s (m/s); empty means zero (rest)
};

/// Checks a request against limits: sizes, NaN/Inf, positions inside the limits, |v| within the
/// velocity limit, and that a moving joint can still brake before its position limit. Returns
/// kOk or kInvalidInput; on failure *message (when not null) names the field, the joint and the
/// value, e.g. "qf[2] (elbow) = 3.1 rad is outside the position limits [-2.618, 2.618] rad".
/// Allocates only when it fails.
MotionResult validate(const MotionLimits& limits, const MotionInput& input, std::string* message);

/// Checks one named state vector (q or v) on its own; used by planners with other targets.
/// kind is 'q' (positions within limits) or 'v' (within the velocity limit).
MotionResult validate_state(const MotionLimits& limits, const JointVector& values,
                            std::string_view field, char kind, std::string* message);

}  // namespace dockplan::solver
