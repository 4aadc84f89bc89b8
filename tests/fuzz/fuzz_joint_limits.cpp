// joint_limits.yaml (MoveIt's convention): read_joint_limits_yaml.
#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int joint_limits(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input(data, size, "fuzz.joint_limits.yaml");
  return expect_only<solver::ModelError>("joint_limits", [&] { (void)solver::read_joint_limits_yaml(file); });
}

}  // namespace dockplan::fuzz
