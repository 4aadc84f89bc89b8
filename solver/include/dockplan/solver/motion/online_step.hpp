#pragma once
// The online limit step (Ruckig-style contract): once per control cycle, from the current commanded
// state toward a possibly moving target, the next state under position, velocity and acceleration
// limits, and jerk limits when the MotionLimits carry them. Each step follows the time-optimal acceleration-limited profile to the target's moving
// state (the target velocity is fed forward, so a drifting target is tracked without
// stop-and-go), then a safety filter makes
// sure every joint can still brake before its position limits whatever comes next.

#include <array>
#include <string_view>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

/// What update() did. Negative values are failures the step recovered from by holding.
enum class OnlineResult {
  kWorking = 0,        ///< moving toward the target
  kReached = 1,        ///< on the target state (moving with it, for a moving target)
  kInvalidInput = -1,  ///< a NaN/Inf or wrongly sized target, state or dt: decelerated instead
};
std::string_view to_string(OnlineResult result);

/// One cycle's input. Sizes must equal the limits' dof(). Units rad, rad/s, rad/s² (m for
/// prismatic joints), s.
struct OnlineInput {
  JointVector q;          ///< current commanded positions
  JointVector qd;         ///< current commanded velocities
  JointVector qdd;        ///< current commanded accelerations: with jerk limits the next
                          ///< acceleration is within jerk·dt of these (a NaN or wrongly sized
                          ///< qdd counts as the last output's, else 0); unused without
  JointVector target_q;   ///< where the joints should be (clamped into the position limits)
  JointVector target_qd;  ///< how fast the target moves (clamped, see OnlineStepOptions)
  double dt_s = 0.0;      ///< cycle time, s (> 0, at most OnlineStepOptions::max_dt_factor × the
                          ///< nominal cycle)
};

/// One cycle's output: the next commanded state, within every limit, never NaN.
struct OnlineOutput {
  JointVector q;
  JointVector qd;
  JointVector qdd;
  OnlineResult result = OnlineResult::kInvalidInput;
  /// Joints whose profile step had to be replaced by the braking-safe step this cycle.
  int filtered_joints = 0;
};

/// Settings of OnlineStep; defaults in brackets.
struct OnlineStepOptions {
  /// |q − target| and |q̇ − target q̇| below which a joint counts as on its target, rad, rad/s
  /// [1e-9].
  double reached_tolerance = 1e-9;
  /// Largest target speed as a fraction of each joint's velocity limit [0.95]: a target moving at
  /// the limit could never be caught up with.
  double target_speed_fraction = 0.95;
  /// Largest accepted dt as a multiple of the nominal cycle [4]; a longer dt (a late tick) is
  /// clamped to it. The braking margin below is computed for it.
  double max_dt_factor = 4.0;
};

/// The online step for one chain's limits. Holds the limits (copied once) and the last output,
/// nothing else; update() never allocates and never throws. Without jerk limits accelerations
/// may switch between ±amax from one cycle to the next. With jerk limits (MotionLimits::jerk
/// non-empty) each output's acceleration is within jerk·dt of the input's (the acceleration ramps
/// linearly over the cycle), chosen nearest the jerk-free step's acceleration such that the joint
/// can still, with a jerk-limited ramp, bring its acceleration to 0 before its velocity limit and
/// come to rest before its position limits; the braking distance is that of the jerk-limited
/// profile. This is a safety filter around the jerk-free step, not a jerk-time-optimal profile:
/// near a target it may overshoot a little and settle over a few ramps.
class OnlineStep {
 public:
  /// nominal_dt_s: the control period, s (> 0). Throws std::invalid_argument for a non-positive
  /// or non-finite period or limits without a joint.
  OnlineStep(const MotionLimits& limits, double nominal_dt_s, const OnlineStepOptions& options = {});

  /// The next state toward (target_q, target_qd) from (q, qd). A non-finite or wrongly sized
  /// target, or dt, holds instead (decelerates within the limits) and returns kInvalidInput; a
  /// non-finite current state brakes from the last output (or from rest at the current finite
  /// entries clamped into the limits when there is none).
  OnlineResult update(const OnlineInput& input, OnlineOutput* output);

  /// Decelerates from (q, qd) at full braking within the limits for dt_s (nominal when not
  /// finite / positive). Never fails.
  void hold(const JointVector& q, const JointVector& qd, double dt_s, OnlineOutput* output);
  /// The same from the acceleration qdd (with jerk limits the braking ramps from it; without
  /// them qdd is ignored).
  void hold(const JointVector& q, const JointVector& qd, const JointVector& qdd, double dt_s,
            OnlineOutput* output);

  /// True when (q, qd) is within the limits and every joint can still brake before its position
  /// limits under this step's discretisation (up to 1e-9 rad of accumulated round-off): the
  /// invariant update() keeps. With jerk limits: at zero acceleration, braking with the jerk-
  /// limited profile (update() keeps the invariant for the acceleration it outputs).
  bool braking_safe(const JointVector& q, const JointVector& qd) const;

  /// Moves (q, qd) into the braking-safe set (q clamped into the limits, |qd| reduced until the
  /// joint can brake in time): a start state for a measured arm state.
  void make_safe(JointVector* q, JointVector* qd) const;

  int dof() const { return dof_; }
  bool jerk_limited() const { return jerk_limited_; }
  double nominal_dt() const { return nominal_dt_; }

 private:
  struct JointState {
    double q, v, a;
  };
  JointState step_joint(int i, double q0, double v0, double qt, double vt, double dt,
                        bool* filtered) const;
  JointState brake_joint(int i, double q0, double v0, double dt) const;
  JointState safe_constant_acceleration(int i, double q0, double v0, double a_wanted,
                                        double dt) const;
  bool joint_safe(int i, double q, double v, double slack) const;
  double braking_distance(int i, double speed) const;
  // Jerk limits: the farthest travel toward the sign of v from (v, a) to rest, jerk-limited.
  double jerk_stop_distance(int i, double v, double a) const;
  JointState jerk_joint(int i, double q0, double v0, double a0, double a_wanted,
                        double dt) const;
  bool jerk_safe(int i, double q, double v, double a, double slack) const;
  double clamp_dt(double dt) const;

  int dof_ = 0;
  double nominal_dt_ = 0.0;
  double max_dt_ = 0.0;
  OnlineStepOptions options_;
  std::array<double, kMaxDof> lower_{}, upper_{}, vmax_{}, amax_{}, margin_{};
  std::array<double, kMaxDof> jmax_{}, jerk_margin_{};
  bool jerk_limited_ = false;
  JointVector last_q_, last_qd_, last_qdd_;
  bool has_last_ = false;
};

}  // namespace dockplan::solver
