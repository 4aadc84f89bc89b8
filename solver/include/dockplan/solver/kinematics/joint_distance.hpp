#pragma once
// How far apart two joint configurations are: continuous joints measured the short way round,
// every other joint (revolute with limits, prismatic) as the plain difference. The one definition
// the IK, the analysis and the metric share.

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

/// Two configurations of one path closer than this (joint_distance, rad or m) are one docking
/// pose. The IK converges to a residual of 1e-9; on the reference arms that moves a joint by
/// well under 1e-6 rad, while two distinct IK branches differ by tenths of a radian: 1e-5 sits
/// between both by orders of magnitude, so neither duplicates survive nor branches merge.
inline constexpr double kSamePoseTolerance = 1e-5;

/// dq moved into [-π, π] by whole turns: the short way round for a joint that wraps. NaN stays
/// NaN (a caller that must not lose a joint checks for it).
double wrapped_angle(double dq);

/// to - from for one joint: wrapped_angle() for a continuous joint, the plain difference for a
/// revolute joint with limits (q and q + 2π are distinct configurations there) and a prismatic one.
double joint_delta(JointType type, double from, double to);

/// max_i |joint_delta(i)| over the chain's joints (rad, m): the largest single joint move between
/// a and b, which must both have chain.dof() entries. NaN when any entry is NaN.
double joint_distance(const KinematicChain& chain, const JointVector& a, const JointVector& b);

}  // namespace dockplan::solver
