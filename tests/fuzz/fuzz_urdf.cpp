// URDF: the chain (KinematicChain::FromUrdfFile, with the reference arm's limits file so that a
// URDF naming its joints loads) and, when it loads, its collision geometry (ClearanceModel::Load).
#include <algorithm>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "dockplan/solver/kinematics/reach.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int urdf(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input(data, size, "fuzz.urdf");
  return expect_only<solver::ModelError>("urdf", [&] {
    solver::ChainOptions options;
    options.joint_limits_yaml = DOCKPLAN_SOURCE_DIR "/models/reference_5dof.joint_limits.yaml";
    const auto chain = solver::KinematicChain::FromUrdfFile(file, options);
    // What a loaded chain promises: every joint's limits usable, its kinematics defined.
    solver::JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) q[i] = std::clamp(0.0, chain.joint(i).limits.lower, chain.joint(i).limits.upper);
    (void)chain.X_RT(q);
    (void)solver::reach_upper_bound(chain);
    const auto clearance = solver::ClearanceModel::Load(chain, file, scratch_dir() / "none.srdf");
    (void)clearance.min_clearance(q.data());
  });
}

}  // namespace dockplan::fuzz
