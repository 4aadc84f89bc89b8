#pragma once
// How far a chain reaches: the largest distance from its first joint's axis to the tip.

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

/// Reach of a chain, m: the maximum over configurations within the position limits of the distance
/// from the first joint's axis line to the tip. Found by a deterministic sample of the joint box
/// (2,000 configurations) refined by projected gradient ascent with the analytic Jacobian; a lower
/// bound that is exact for serial arms whose maximum is a stationary point or a limit corner.
double reach(const KinematicChain& chain);

/// Largest distance (m) from the point p_R (root frame) to the tip over configurations within the
/// position limits, found the same way as reach(). With p_R the first joint's origin it bounds
/// where the arm can grasp at all.
double reach_from_point(const KinematicChain& chain, const Eigen::Vector3d& p_R);

/// An upper bound (m) on the distance from the first joint's origin to the tip over every
/// configuration: the rigid offsets after that origin summed (triangle inequality) plus each
/// prismatic joint's largest travel. Sound for any chain, unlike the sampled reach(): use it to
/// reject a path, which must never turn away one the arm can grasp.
double reach_upper_bound(const KinematicChain& chain);

}  // namespace dockplan::solver
