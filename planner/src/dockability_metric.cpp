#include "dockplan/planner/dockability_metric.hpp"

#include <cmath>
#include <algorithm>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"

namespace dockplan::planner {
namespace {

std::vector<bool> wrapping_joints(const solver::KinematicChain& chain) {
  std::vector<bool> wraps;
  for (const auto& joint : chain.joints()) wraps.push_back(joint.type == solver::JointType::kContinuous);
  return wraps;
}

bool has_poses(const PoseGridView& poses, int k) {
  return poses.first[static_cast<std::size_t>(k) + 1] > poses.first[static_cast<std::size_t>(k)];
}

}  // namespace

TransferTime::TransferTime(const solver::KinematicChain& chain, bool acceleration_aware)
    : TransferTime(chain.velocity_limits(), chain.acceleration_limits(), wrapping_joints(chain),
                   acceleration_aware) {}

TransferTime::TransferTime(const solver::JointVector& velocity,
                           const solver::JointVector& acceleration, std::vector<bool> wraps,
                           bool acceleration_aware)
    : velocity_(velocity),
      acceleration_(acceleration),
      wraps_(std::move(wraps)),
      acceleration_aware_(acceleration_aware) {
  if (acceleration_.size() != velocity_.size() || wraps_.size() != static_cast<std::size_t>(velocity_.size())) {
    throw std::invalid_argument("TransferTime: velocity, acceleration and wraps sizes differ");
  }
  for (int i = 0; i < velocity_.size(); ++i) {
    if (!(velocity_[i] > 0.0) || !std::isfinite(velocity_[i])) {
      throw std::invalid_argument("TransferTime: velocity[" + std::to_string(i) +
                                  "] = " + std::to_string(velocity_[i]) + ": must be finite and > 0");
    }
    if (acceleration_aware_ && (!(acceleration_[i] > 0.0) || !std::isfinite(acceleration_[i]))) {
      throw std::invalid_argument("TransferTime: acceleration[" + std::to_string(i) + "] = " +
                                  std::to_string(acceleration_[i]) + ": must be finite and > 0");
    }
  }
}

// Rest-to-rest minimum time of one joint from the analytic synchronized profile. Any
// longer duration is feasible for a joint, so synchronising all joints to the slowest keeps t_AP
// the largest of these times.
double TransferTime::joint_time(int joint, double dq) const {
  const double v = velocity_[joint];
  if (!acceleration_aware_) return std::abs(dq) / v;
  return solver::minimum_joint_time(0.0, 0.0, dq, v, acceleration_[joint]);
}

double TransferTime::operator()(const solver::JointVector& q_from,
                                const solver::JointVector& q_to) const {
  double t = 0.0;
  for (int i = 0; i < q_from.size(); ++i) {
    double dq = q_to[i] - q_from[i];
    if (wraps_[static_cast<std::size_t>(i)]) dq = solver::wrapped_angle(dq);
    if (std::isnan(dq)) {
      throw std::invalid_argument("TransferTime: joint " + std::to_string(i) + " moves from " +
                                  std::to_string(q_from[i]) + " to " + std::to_string(q_to[i]) +
                                  ": not a number");
    }
    t = std::max(t, joint_time(i, dq));
  }
  return t;
}

std::vector<std::pair<int, int>> metric_neighbours(double step_m, double d_th_m) {
  const double r = d_th_m / step_m;
  // Strict d_AP < d_th, with a relative margin so a neighbour exactly at d_th (0.1 / 0.025 = 4
  // up to rounding) is excluded whatever the rounding of the ratio.
  const double r2 = r * r * (1.0 - 1e-9);
  const int reach = static_cast<int>(std::ceil(r));
  std::vector<std::pair<int, int>> out;
  for (int di = -reach; di <= reach; ++di) {
    for (int dj = -reach; dj <= reach; ++dj) {
      if ((di != 0 || dj != 0) && static_cast<double>(di * di + dj * dj) < r2) out.emplace_back(di, dj);
    }
  }
  return out;
}

MetricResult dockability_metric(const PoseGridView& poses, double step_m, double d_th_m,
                                const TransferTime& transfer) {
  const int n = poses.n;
  const auto neighbours = metric_neighbours(step_m, d_th_m);
  std::vector<double> distance;
  for (const auto& [di, dj] : neighbours) distance.push_back(step_m * std::hypot(di, dj));

  MetricResult result;
  result.metric_mps.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  result.best_pose.assign(result.metric_mps.size(), -1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int k = i * n + j;
      const int begin = poses.first[static_cast<std::size_t>(k)];
      const int end = poses.first[static_cast<std::size_t>(k) + 1];
      if (begin == end) continue;
      result.best_pose[static_cast<std::size_t>(k)] = begin;
      // Any neighbour without a pose (or off the grid) caps every pose of P at 0.
      bool all_feasible = true;
      for (const auto& [di, dj] : neighbours) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= n || b >= n || !has_poses(poses, a * n + b)) {
          all_feasible = false;
          break;
        }
      }
      if (!all_feasible) continue;
      double best = -1.0;
      for (int p = begin; p < end; ++p) {
        const auto& q_P = poses.q[static_cast<std::size_t>(p)];
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t e = 0; e < neighbours.size() && m > best; ++e) {
          const int A = (i + neighbours[e].first) * n + (j + neighbours[e].second);
          double t_min = std::numeric_limits<double>::infinity();
          for (int a = poses.first[static_cast<std::size_t>(A)]; a < poses.first[static_cast<std::size_t>(A) + 1]; ++a) {
            t_min = std::min(t_min, transfer(q_P, poses.q[static_cast<std::size_t>(a)]));
          }
          const double v = t_min > 0.0 ? distance[e] / t_min : std::numeric_limits<double>::infinity();
          m = std::min(m, v);
        }
        if (m > best) {
          best = m;
          result.best_pose[static_cast<std::size_t>(k)] = p;
        }
      }
      result.metric_mps[static_cast<std::size_t>(k)] = best;
    }
  }
  return result;
}

solver::JointVector mid_range(const solver::KinematicChain& chain) {
  solver::JointVector mid(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const solver::Joint& joint = chain.joint(i);
    mid[i] = joint.type == solver::JointType::kContinuous ? 0.0 : 0.5 * (joint.limits.lower + joint.limits.upper);
  }
  return mid;
}

std::vector<int> select_continuous_branch(const PoseGridView& poses,
                                          const solver::JointVector& mid_range,
                                          const TransferTime& transfer) {
  const int n = poses.n;
  const std::size_t size = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  std::vector<int> chosen(size, -1);
  auto fastest_from = [&](const solver::JointVector& from, int k) {
    int best = -1;
    double best_t = std::numeric_limits<double>::infinity();
    for (int p = poses.first[static_cast<std::size_t>(k)]; p < poses.first[static_cast<std::size_t>(k) + 1]; ++p) {
      const double t = transfer(from, poses.q[static_cast<std::size_t>(p)]);
      if (t < best_t) best_t = t, best = p;
    }
    return best;
  };
  // Roots in order of distance from the central path (doubled coordinates keep it integer).
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(size); ++k) {
    if (has_poses(poses, k)) order.push_back(k);
  }
  auto centre_distance = [n](int k) {
    const long di = 2L * (k / n) - (n - 1), dj = 2L * (k % n) - (n - 1);
    return di * di + dj * dj;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return centre_distance(a) < centre_distance(b); });
  std::deque<int> queue;
  for (int root : order) {
    if (chosen[static_cast<std::size_t>(root)] >= 0) continue;
    chosen[static_cast<std::size_t>(root)] = fastest_from(mid_range, root);
    queue.push_back(root);
    while (!queue.empty()) {
      const int k = queue.front();
      queue.pop_front();
      const int i = k / n, j = k % n;
      const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& ab : next) {
        if (ab[0] < 0 || ab[1] < 0 || ab[0] >= n || ab[1] >= n) continue;
        const int A = ab[0] * n + ab[1];
        if (chosen[static_cast<std::size_t>(A)] >= 0 || !has_poses(poses, A)) continue;
        chosen[static_cast<std::size_t>(A)] =
            fastest_from(poses.q[static_cast<std::size_t>(chosen[static_cast<std::size_t>(k)])], A);
        queue.push_back(A);
      }
    }
  }
  return chosen;
}

}  // namespace dockplan::planner
