#include "ik/chain_structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace dockplan::solver::internal {
namespace {

// Structural zeros come out of the Jacobian as rounding of unit-sized terms.
constexpr double kZero = 1e-9;

struct Sample {
  TipPose<double> pose;
  Jacobian J;
};

Sample evaluate(const KinematicChain& chain, const JointVector& q) {
  Sample s;
  s.J = Jacobian(6, chain.dof());
  chain.pose_and_jacobian(q.data(), &s.pose, &s.J);
  return s;
}

// A joint that moves neither the TCP nor its x axis: a roll about that axis with the TCP on it.
// Axis mode constrains nothing else, so such a joint is free there; in full mode it sets the roll.
bool keeps_tcp_axis(const KinematicChain& chain, const std::vector<Sample>& samples, int i) {
  if (chain.joint(i).is_prismatic()) return false;
  return std::all_of(samples.begin(), samples.end(), [&](const Sample& s) {
    const Eigen::Vector3d v = s.J.col(i).head<3>(), w = s.J.col(i).tail<3>();
    return v.norm() < kZero && w.cross(s.pose.R_RT.col(0)).norm() < kZero;
  });
}

// A joint keeps the plane with normal a: a revolute one turns about a, a prismatic one slides
// within the plane.
bool keeps_plane(const KinematicChain& chain, const Sample& s, int k, const Eigen::Vector3d& a) {
  return chain.joint(k).is_prismatic() ? std::abs(s.J.col(k).head<3>().dot(a)) < kZero
                                       : s.J.col(k).tail<3>().cross(a).norm() < kZero;
}

// v moved by whole turns into the joint's limits; nothing when no turn fits.
std::optional<double> within_limits_by_turns(const Joint& joint, double v) {
  if (joint.type == JointType::kContinuous || (v >= joint.limits.lower && v <= joint.limits.upper)) return v;
  constexpr double kTurn = 2.0 * std::numbers::pi;
  const double lowered = v - kTurn * std::ceil((v - joint.limits.upper) / kTurn);  // largest <= upper
  if (lowered >= joint.limits.lower) return lowered;
  return std::nullopt;
}

}  // namespace

ChainStructure ChainStructure::Of(const KinematicChain& chain, OrientationMode mode,
                                  std::span<const JointVector> samples) {
  ChainStructure out;
  const int n = chain.dof();
  if (samples.empty() || n < 2) return out;
  std::vector<Sample> evaluated;
  for (const JointVector& q : samples) evaluated.push_back(evaluate(chain, q));
  // Such joints leave TCP and x axis where they are, so planarity is judged without them.
  std::vector<char> free(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    free[static_cast<std::size_t>(i)] = keeps_tcp_axis(chain, evaluated, i);
    if (free[static_cast<std::size_t>(i)] && mode == OrientationMode::kAxis) out.free_joints.push_back(i);
  }
  const auto is_free_joint = [&](int k) { return free[static_cast<std::size_t>(k)] != 0; };

  // The turning joint: the first revolute one; joints before it may only slide along its axis
  // (a rail), which leaves its axis line where it is.
  int t = 0;
  while (t < n && (chain.joint(t).is_prismatic() || is_free_joint(t))) ++t;
  if (t >= n) return out;
  const Sample& first = evaluated.front();
  out.axis = first.J.col(t).tail<3>().normalized();
  for (int k = 0; k < t; ++k) {
    if (!is_free_joint(k) && first.J.col(k).head<3>().cross(out.axis).norm() > kZero) return out;
  }
  for (int j = t + 1; j < n && out.plane_joint < 0; ++j) {
    if (!is_free_joint(j) && !chain.joint(j).is_prismatic()) out.plane_joint = j;
  }
  if (out.plane_joint < 0) return out;
  // v_t = ω_t × (p_T - o_t): the foot of the TCP on the axis is p_T + ω_t × v_t.
  const Eigen::Vector3d v_t = first.J.col(t).head<3>();
  out.axis_point = first.pose.p_RT + out.axis.cross(v_t);

  double offset = std::numeric_limits<double>::quiet_NaN();
  for (const Sample& s : evaluated) {
    if ((s.J.col(t).tail<3>().normalized() - out.axis).norm() > kZero) return out;
    const Eigen::Vector3d a = s.J.col(out.plane_joint).tail<3>();
    if (std::abs(a.dot(out.axis)) > kZero || std::abs(a.dot(s.pose.R_RT.col(0))) > kZero) return out;
    for (int k = t + 1; k < n; ++k) {
      if (!is_free_joint(k) && !keeps_plane(chain, s, k, a)) return out;
    }
    const double e = (s.pose.p_RT - out.axis_point).dot(a);
    if (std::isnan(offset)) offset = e;
    if (std::abs(e - offset) > kZero) return out;
  }
  out.planar = true;
  out.turning_joint = t;
  out.offset_m = offset;
  return out;
}

double ChainStructure::plane_distance(const ApproachPath& path) const {
  if (!planar) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d c = axis.cross(path.direction().d());
  if (c.norm() < kZero) return 0.0;
  // The plane's normal a must be perpendicular to the axis and to the TCP x axis, -d: a = ±c/|c|.
  const double r = (path.p_DP() - axis_point).dot(c.normalized());
  return std::abs(std::abs(r) - std::abs(offset_m));
}

std::optional<Eigen::Vector3d> ChainStructure::path_plane_normal(const ApproachPath& path) const {
  if (!planar) return std::nullopt;
  const Eigen::Vector3d c = axis.cross(path.direction().d());
  if (c.norm() < kZero) return std::nullopt;
  return c.normalized();
}

void ChainStructure::align(const KinematicChain& chain, const ApproachPath& path, JointVector* q) const {
  const std::optional<Eigen::Vector3d> normal = path_plane_normal(path);
  if (!normal) return;
  Jacobian J(6, chain.dof());
  TipPose<double> pose;
  chain.pose_and_jacobian(q->data(), &pose, &J);
  const Eigen::Vector3d a = J.col(plane_joint).tail<3>();
  const double r = (path.p_DP() - axis_point).dot(*normal);
  // The sign of a for which the plane (p - axis_point)·a = offset_m holds the path; either one
  // when the plane passes through the axis, and then the nearer turn.
  const bool through_axis = std::abs(offset_m) < kZero;
  double sign = std::abs(r - offset_m) <= std::abs(r + offset_m) ? 1.0 : -1.0;
  if (through_axis) sign = a.dot(*normal) >= 0.0 ? 1.0 : -1.0;
  const auto turned = [&](double s) {
    const Eigen::Vector3d goal = s * *normal;
    return (*q)[turning_joint] + std::atan2(axis.dot(a.cross(goal)), a.dot(goal));
  };
  const Joint& joint = chain.joint(turning_joint);
  std::optional<double> value = within_limits_by_turns(joint, turned(sign));
  // The nearer plane's turn may fit the joint's limits by no whole turn where the other one does:
  // a seed near a limit would otherwise start every solve from a pose it cannot have.
  if (!value && through_axis) value = within_limits_by_turns(joint, turned(-sign));
  (*q)[turning_joint] = value ? *value : turned(sign);
}

}  // namespace dockplan::solver::internal
