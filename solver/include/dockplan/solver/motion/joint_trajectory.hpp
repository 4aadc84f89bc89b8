#pragma once
// A joint trajectory with piecewise-constant accelerations, or with piecewise-constant jerks
// (piecewise-linear accelerations): knots t_0 = 0 < ... < t_N = T, the state (q, q̇) at each knot,
// and per segment the acceleration at its start and its jerk. Velocities are then piecewise
// quadratic at most and positions piecewise cubic, so the limits at every t follow from a few
// numbers per segment.

#include <string>

#include <Eigen/Core>

#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

class SynchronizedProfile;

/// Immutable after construction. Units: s, rad, rad/s, rad/s² (m, m/s, m/s² for prismatic).
class JointTrajectory {
 public:
  JointTrajectory() = default;
  /// knots: N + 1 increasing times from 0; q0, v0: the state at t = 0; accelerations: dof x N.
  /// Knot states are integrated from the start, so the trajectory is continuous by construction.
  /// Throws std::invalid_argument on inconsistent sizes or non-increasing knots.
  JointTrajectory(Eigen::VectorXd knots, const JointVector& q0, const JointVector& v0,
                  Eigen::MatrixXd accelerations);
  /// As above with jerks (dof x N): in segment k, q̈(t) = accelerations(:, k) + jerks(:, k)·(t − t_k).
  JointTrajectory(Eigen::VectorXd knots, const JointVector& q0, const JointVector& v0,
                  Eigen::MatrixXd accelerations, Eigen::MatrixXd jerks);
  /// The analytic profile as a trajectory: its phase switches of all joints become knots.
  static JointTrajectory FromProfile(const SynchronizedProfile& profile);

  int dof() const { return static_cast<int>(q_.rows()); }
  int segments() const { return static_cast<int>(a_.cols()); }
  double duration() const { return knots_.size() > 0 ? knots_[knots_.size() - 1] : 0.0; }
  const Eigen::VectorXd& knots() const { return knots_; }
  /// Knot states (dof x N+1), segment accelerations at each segment's start and segment jerks
  /// (dof x N; all zero for a piecewise-constant-acceleration trajectory).
  const Eigen::MatrixXd& knot_positions() const { return q_; }
  const Eigen::MatrixXd& knot_velocities() const { return v_; }
  const Eigen::MatrixXd& accelerations() const { return a_; }
  const Eigen::MatrixXd& jerks() const { return j_; }

  /// State at t, clamped to [0, T] (held at the final state after T). Outputs may be null and
  /// point at dof() values each. No allocation.
  void sample(double t, double* q, double* v, double* a) const;

  /// Exact extremes of joint i over segment k: least and largest position, largest |velocity|.
  void extremes(int i, int k, double* q_min, double* q_max, double* v_abs) const;

 private:
  Eigen::VectorXd knots_;
  Eigen::MatrixXd q_;
  Eigen::MatrixXd v_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd j_;
};

/// How close a trajectory comes to its limits: each ratio is the worst |value| / limit over all
/// joints and times (<= 1 keeps the limit), position_margin the least distance to a position
/// limit (negative when outside).
struct LimitCheck {
  bool ok = true;
  double velocity_ratio = 0.0;
  double acceleration_ratio = 0.0;
  double jerk_ratio = 0.0;  ///< only when limits.jerk() is set
  double position_margin = 0.0;
  std::string violation;  ///< the first violation found, naming the joint, the time and the value
};

/// Checks a trajectory at samples_per_segment evenly spaced times inside every segment and, exactly,
/// at each segment's extremes (knots, where the velocity crosses zero, where the acceleration
/// does), with a relative tolerance of 1e-9 on each limit; jerks too when limits.jerk() is set.
LimitCheck check_limits(const MotionLimits& limits, const JointTrajectory& trajectory,
                        int samples_per_segment = 20);

}  // namespace dockplan::solver
