#pragma once
// Private to the clearance model: collision bodies with their FCL geometry and bounding capsules,
// and the immutable data a ClearanceModel shares between copies.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/collision_geometry.h>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

/// Whether a witness point on a body's outer bounding capsule lies on the body itself: then a
/// capsule distance with both witnesses on their bodies is the exact body distance (each capsule
/// contains its body, and the two witness points belong to the bodies).
enum class CapsuleFit {
  kExact,  ///< the body is its capsule (a sphere)
  kSide,   ///< on the body when |z_K| <= side_half_length (a cylinder's curved side)
  kNever,  ///< a box: the capsule only bounds it
};

/// One URDF <collision> element of a link, riding on a joint frame.
struct CollisionBody {
  std::string link;
  int joint = -1;                                     ///< movable joint it rides on; -1: static
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();  ///< shape frame C in J (in R if static)
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;  ///< FCL shape, centred in C
  /// Capsule frame K = C rotated so that K's z is the capsule axis: X_CK has no translation.
  Eigen::Matrix3d R_CK = Eigen::Matrix3d::Identity();
  fcl::Capsuled outer{1.0, 0.0};  ///< contains the body
  fcl::Capsuled inner{1.0, 0.0};  ///< contained in the body (only when has_inner)
  /// False for a mesh: no capsule is known to lie inside it, so capsules never prove it too close.
  bool has_inner = true;
  /// A mesh's vertices in C: its support function (penetration depth of the convex hull).
  std::shared_ptr<const std::vector<Eigen::Vector3d>> vertices;
  /// A cylinder's second pair of capsules, tighter near its flat ends (where the first pair leaves
  /// a gap of one radius each way): outer_end (radius sqrt(r² + e²), length L − 2e, e = min(r, L/2))
  /// reaches only 0.41 e past an end face; inner_thin (radius e/4, length L − e/2) reaches to e/8
  /// of it.
  bool has_end_capsules = false;
  fcl::Capsuled outer_end{1.0, 0.0};
  fcl::Capsuled inner_thin{1.0, 0.0};
  CapsuleFit fit = CapsuleFit::kNever;
  double side_half_length = 0.0;  ///< for kSide: half the cylinder's length, m
};

/// The two bodies of a checked pair, as indices into internal::ClearanceData::bodies.
struct PairBodies {
  int a = -1;
  int b = -1;
};

namespace internal {
struct ClearanceData {
  KinematicChain chain;
  std::vector<CollisionBody> bodies;  ///< static bodies first, then arm bodies in chain order
  std::vector<CheckedPair> pairs;
  std::vector<PairBodies> pair_bodies;  ///< parallel to pairs
  std::vector<AllowedCollision> allowed;
  std::filesystem::path srdf;
  std::vector<std::string> warnings;
};
}  // namespace internal

/// The SRDF's disable_collisions entries. robot: the URDF's robot name; links: every link name of
/// the URDF. Throws ModelError naming the file, line and element (see ClearanceModel::Load).
std::vector<AllowedCollision> read_allowed_collisions(const std::filesystem::path& srdf,
                                                      const std::string& robot,
                                                      const std::vector<std::string>& links);

}  // namespace dockplan::solver
