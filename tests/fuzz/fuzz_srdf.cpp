// SRDF: the disable_collisions list read against the reference arm's robot and link names.
#include <string>
#include <vector>

#include "collision/clearance_body.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int srdf(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input(data, size, "fuzz.srdf");
  static const std::vector<std::string> links{"ds_body", "base_link", "slew_link", "upper_arm", "forearm",
                                              "wrist", "gripper", "tcp"};
  return expect_only<solver::ModelError>("srdf", [&] {
    (void)solver::read_allowed_collisions(file, "reference_5dof", links);
  });
}

}  // namespace dockplan::fuzz
