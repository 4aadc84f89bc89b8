#include "dockplan/solver/kinematics/joint_distance.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace dockplan::solver {

double wrapped_angle(double dq) {
  // std::remainder rounds the quotient to nearest: the result lies in [-π, π] exactly.
  return std::remainder(dq, 2.0 * std::numbers::pi);
}

double joint_delta(JointType type, double from, double to) {
  const double dq = to - from;
  return type == JointType::kContinuous ? wrapped_angle(dq) : dq;
}

double joint_distance(const KinematicChain& chain, const JointVector& a, const JointVector& b) {
  double distance = 0.0;
  for (int i = 0; i < chain.dof(); ++i) {
    const double delta = std::abs(joint_delta(chain.joint(i).type, a[i], b[i]));
    if (std::isnan(delta)) return std::numeric_limits<double>::quiet_NaN();
    distance = std::max(distance, delta);
  }
  return distance;
}

}  // namespace dockplan::solver
