#include "dockplan/solver/kinematics/joint.hpp"

namespace dockplan::solver {

std::string_view to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "unknown";
}

}  // namespace dockplan::solver
