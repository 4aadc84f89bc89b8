#pragma once
// The analytic synchronized profile: per joint the minimum time under velocity and acceleration
// limits to come to rest at a target, all joints stretched to the slowest one's time T*. It is the
// fast path of joint motion and the oracle the Ipopt solver is measured against.

#include <array>
#include <string>

#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

/// One joint's motion: accelerate at a1 for t1, cruise at vc for t2, accelerate at a3 for t3
/// (each |a| equals the joint's acceleration limit or is zero), then rest at the target.
/// Units: s, rad/s, rad/s² (m/s, m/s² for prismatic joints).
struct JointProfile {
  double q0 = 0.0;
  double v0 = 0.0;
  double t1 = 0.0, a1 = 0.0;
  double t2 = 0.0, vc = 0.0;
  double t3 = 0.0, a3 = 0.0;

  double duration() const { return t1 + t2 + t3; }
  /// Position, velocity and acceleration at time t >= 0 (at rest after duration()).
  void sample(double t, double* q, double* v, double* a) const;
};

/// Shortest time (s) for one joint to go from (q0, v0) to rest at qf with |v| <= vmax,
/// |a| <= amax. Rest to rest: the trapezoid T = |Δ|/vmax + vmax/amax when |Δ| >= vmax²/amax,
/// else the triangle T = 2 sqrt(|Δ|/amax). Assumes |v0| <= vmax and positive limits.
double minimum_joint_time(double q0, double v0, double qf, double vmax, double amax);

/// The profile of one joint from (q0, v0) to rest at qf lasting exactly T >= its minimum time:
/// full acceleration phases around a cruise at the smallest sufficient speed. False when no such
/// profile exists (T below the minimum time beyond round-off).
bool stretched_joint_profile(double q0, double v0, double qf, double vmax, double amax, double T,
                             JointProfile* profile);

/// All joints from (q0, v0) to rest at qf, arriving together at T* = the largest minimum time.
/// A fixed-capacity value: computing one never allocates.
class SynchronizedProfile {
 public:
  int dof() const { return dof_; }
  /// T*, s.
  double duration() const { return duration_; }
  /// Index of the joint whose minimum time is T* (the one that limits the motion).
  int limiting_joint() const { return limiting_joint_; }
  const JointProfile& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  /// Positions, velocities and accelerations at t (each dof() values; any may be null).
  void sample(double t, double* q, double* v, double* a) const;

 private:
  friend MotionResult synchronized_profile(const MotionLimits&, const MotionInput&,
                                           SynchronizedProfile*, std::string*, double);
  int dof_ = 0;
  int limiting_joint_ = 0;
  double duration_ = 0.0;
  std::array<JointProfile, kMaxDof> joints_{};
};

/// Computes the synchronized profile of input (vf must be empty or zero: the profile ends at
/// rest). min_duration_s [0] stretches every joint further, to max(T*, min_duration_s): the warm
/// start of a motion that must arrive at a given time. Returns kOk, or kInvalidInput with
/// *message (when not null) naming the bad field. Sub-microsecond for the reference arm;
/// allocates only on failure.
MotionResult synchronized_profile(const MotionLimits& limits, const MotionInput& input,
                                  SynchronizedProfile* profile, std::string* message = nullptr,
                                  double min_duration_s = 0.0);

}  // namespace dockplan::solver
