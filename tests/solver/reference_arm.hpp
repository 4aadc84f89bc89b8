#pragma once
// The reference arm every solver test uses, loaded once per test binary.

#include <string>

#include "dockplan/solver/kinematic_chain.hpp"

namespace dockplan::testing {

inline std::string reference_urdf() {
  return std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf";
}

inline const solver::KinematicChain& reference_chain() {
  static const solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(reference_urdf());
  return chain;
}

}  // namespace dockplan::testing
