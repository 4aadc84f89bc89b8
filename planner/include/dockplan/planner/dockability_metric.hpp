#pragma once
// The dockability metric m(P) (docs/design.md "Words"): the lateral speed the end effector can match
// from path P to every neighbouring path within the safety distance d_th.

#include <span>
#include <vector>

#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// How long the arm needs from one pose to another: t_AP = max_i t_i(|Δq_i|), with t_i either
/// |Δq_i| / q̇max_i (infinite acceleration, the paper's) or the rest-to-rest time-optimal motion
/// under q̇max_i and q̈max_i (solver::minimum_joint_time, the analytic synchronized profile: all
/// joints stretched to the slowest). Continuous joints move the short way round.
class TransferTime {
 public:
  /// Limits from the chain; acceleration_aware selects the rest-to-rest profile.
  TransferTime(const solver::KinematicChain& chain, bool acceleration_aware);
  /// Explicit limits (rad/s, rad/s²), all > 0, and which joints wrap (continuous).
  TransferTime(const solver::JointVector& velocity, const solver::JointVector& acceleration,
               std::vector<bool> wraps, bool acceleration_aware);

  /// t_AP in s. Sizes must equal dof(). No allocation. Throws std::invalid_argument naming the
  /// joint when a difference is NaN (std::max would silently drop that joint from t_AP).
  double operator()(const solver::JointVector& q_from, const solver::JointVector& q_to) const;
  /// Minimum time of one joint for a displacement |dq| (rad or m) from rest to rest, s.
  double joint_time(int joint, double dq) const;

  int dof() const { return static_cast<int>(velocity_.size()); }
  bool acceleration_aware() const { return acceleration_aware_; }

 private:
  solver::JointVector velocity_;
  solver::JointVector acceleration_;
  std::vector<bool> wraps_;
  bool acceleration_aware_;
};

/// Candidate poses of every path of an n × n grid, grouped by path in flat order: path k owns
/// q[first[k] .. first[k+1]). first has n·n + 1 entries.
struct PoseGridView {
  int n = 0;
  std::span<const int> first;
  std::span<const solver::JointVector> q;
};

/// m(P) for every path, and which of P's poses attains it.
struct MetricResult {
  std::vector<double> metric_mps;  ///< n·n; 0 where P has no pose or a neighbour has none
  std::vector<int> best_pose;      ///< n·n index into the view's q; -1 where P has no pose
};

/// The offsets (di, dj) ≠ (0, 0) of the neighbours A with d_AP = step·√(di² + dj²) < d_th.
std::vector<std::pair<int, int>> metric_neighbours(double step_m, double d_th_m);

/// The metric under the `best` policy: for each pose of P, v_A = d_AP / t_AP with every
/// neighbour A using its fastest-to-reach pose; m of that pose = min over A; m(P) = the best
/// pose's. A neighbour without a pose, or off the grid, gives v_A = 0. With one pose per path this
/// is the paper's metric (the `continuity` policy passes such a view).
MetricResult dockability_metric(const PoseGridView& poses, double step_m, double d_th_m,
                                const TransferTime& transfer);

/// The middle of each joint's position range, rad (m): the continuity policy's reference. A
/// continuous joint (limits ±inf, whose midpoint is NaN) has 0.
solver::JointVector mid_range(const solver::KinematicChain& chain);

/// The `continuity` policy's one pose per path: in each feasible component (4-neighbourhood),
/// the path nearest the central path takes its pose nearest the middle of the joint ranges; every
/// other path, reached breadth-first, takes the pose fastest to reach from its predecessor's.
/// Returns n·n indices into the view's q, -1 where a path has no pose.
std::vector<int> select_continuous_branch(const PoseGridView& poses,
                                          const solver::JointVector& mid_range,
                                          const TransferTime& transfer);

}  // namespace dockplan::planner
