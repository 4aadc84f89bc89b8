// Study YAML: parse_study (which ends in validate_study), then the reach bound on the reference arm.
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int study(const std::uint8_t* data, std::size_t size) {
  static const auto chain = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf");
  return expect_only<planner::StudyError>("study", [&] {
    const planner::Study s = planner::parse_study(as_text(data, size), "fuzz.yaml");
    if (chain.find_link(s.reference_link) == nullptr) return;  // analyze() refuses it by name
    planner::check_study_reach(s, chain, "fuzz.yaml");
  });
}

}  // namespace dockplan::fuzz
