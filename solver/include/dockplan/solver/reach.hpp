#pragma once
// How far a chain reaches: the largest distance from its first joint's axis to the tip.

#include "dockplan/solver/kinematic_chain.hpp"

namespace dockplan::solver {

/// Reach of a chain, m: the maximum over configurations within the position limits of the distance
/// from the first joint's axis line to the tip. Found by a deterministic sample of the joint box
/// (2,000 configurations) refined by projected gradient ascent with the analytic Jacobian; a lower
/// bound that is exact for serial arms whose maximum is a stationary point or a limit corner.
double reach(const KinematicChain& chain);

}  // namespace dockplan::solver
