#pragma once
// The error a model file (URDF, joint_limits.yaml) raises when it cannot be used.

#include <stdexcept>
#include <string>

namespace dockplan::solver {

/// Thrown while loading a model. what() is one line naming the file and the element at fault,
/// e.g. "arm.urdf: joint 'elbow': <axis xyz="0 0 0"> is zero".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dockplan::solver
