#pragma once
// The reference arm and its limits for the motion tests, plus random configurations.

#include <random>
#include <string>
#include <utility>
#include <vector>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::testing {

inline const solver::KinematicChain& motion_chain() {
  static const solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(
      std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf");
  return chain;
}

inline const solver::MotionLimits& motion_limits() {
  static const solver::MotionLimits limits = solver::MotionLimits::FromChain(motion_chain());
  return limits;
}

/// Uniform in the central `fraction` of each joint's range.
inline solver::JointVector random_q(std::mt19937_64& rng, double fraction = 1.0) {
  const solver::MotionLimits& L = motion_limits();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  solver::JointVector q(L.dof());
  for (int i = 0; i < L.dof(); ++i) {
    q[i] = 0.5 * (L.lower()[i] + L.upper()[i]) + unit(rng) * 0.5 * fraction * (L.upper()[i] - L.lower()[i]);
  }
  return q;
}

/// A limits value for hand-computed cases: every joint vmax, amax and [-10, 10] rad.
inline solver::MotionLimits uniform_limits(int dof, double vmax, double amax) {
  std::vector<std::string> names;
  for (int i = 0; i < dof; ++i) names.push_back(std::string(1, static_cast<char>('a' + i)));
  return solver::MotionLimits(solver::JointVector::Constant(dof, -10.0),
                              solver::JointVector::Constant(dof, 10.0),
                              solver::JointVector::Constant(dof, vmax),
                              solver::JointVector::Constant(dof, amax), std::move(names),
                              std::vector<bool>(static_cast<std::size_t>(dof), false));
}

}  // namespace dockplan::testing
