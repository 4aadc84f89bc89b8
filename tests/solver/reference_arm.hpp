#pragma once
// The reference arm every solver test uses, loaded once per test binary.

#include <random>
#include <string>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::testing {

inline std::string reference_urdf() {
  return std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf";
}

inline const solver::KinematicChain& reference_chain() {
  static const solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(reference_urdf());
  return chain;
}

/// A configuration drawn uniformly within the reference arm's position limits.
inline solver::JointVector random_config(std::mt19937_64& rng) {
  const solver::KinematicChain& chain = reference_chain();
  solver::JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(chain.joint(i).limits.lower,
                                                  chain.joint(i).limits.upper)(rng);
  }
  return q;
}

}  // namespace dockplan::testing
