#pragma once
// Collision clearance of an arm: signed distances (FCL) between the chain's link collision
// geometry and the DS body, and between non-adjacent links, minus an allowed-collision list.

#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

namespace internal {
struct ClearanceData;  // defined privately in solver/src
}  // namespace internal

/// Least distance (m) arm–DS and arm–arm that a docking pose keeps by default.
inline constexpr double kDefaultClearanceM = 0.02;

/// A pair of collision bodies whose distance ClearanceModel checks. Body a always moves with the
/// chain; body b is fixed to the root (the DS body) or is another, non-adjacent arm link.
struct CheckedPair {
  std::string link_a;  ///< arm link of body a
  std::string link_b;  ///< static link (ds_body) or arm link of body b
  bool self = false;   ///< true when link_b moves with the chain too (self-collision pair)
};

/// Signed distance of one checked pair at one configuration. Points and vectors in the root frame
/// R (the URDF root, DS frame), metres.
struct PairDistance {
  int pair = -1;  ///< index into ClearanceModel::pairs(); -1 when there was nothing to check
  /// Signed distance, m: > 0 separated, 0 touching, < 0 penetrating (minus the penetration depth).
  double distance_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_a_R = Eigen::Vector3d::Zero();  ///< witness point on body a, m
  Eigen::Vector3d p_b_R = Eigen::Vector3d::Zero();  ///< witness point on body b, m
  /// Unit vector along which moving body a increases the distance: (p_a − p_b)/distance, i.e.
  /// from p_b to p_a when separated and the opposite way when penetrating.
  Eigen::Vector3d n_R = Eigen::Vector3d::UnitX();
  /// True when FCL's signed distance failed on this penetrating pair and distance_m is minus the
  /// penetration depth of a collision query instead (sign right, magnitude an estimate).
  bool depth_estimated = false;
  /// True when distance_m is the distance of the bodies' bounding capsules, a lower bound (only
  /// from pair_distances() with a finite exact_below_m, for pairs at least that far apart).
  bool bound_only = false;
};

/// The closest pair reported by ClearanceModel::min_clearance().
struct ClearancePair {
  std::string_view link_a;  ///< view into the model's pairs(): valid while the model lives
  std::string_view link_b;
  PairDistance distance;
};

/// One `<disable_collisions link1=".." link2=".." reason=".."/>` entry of the SRDF.
struct AllowedCollision {
  std::string link1;
  std::string link2;
  std::string reason;
};

/// How ClearanceModel::Load finds the files a URDF refers to.
struct ClearanceOptions {
  /// The SRDF. Default "": ClearanceModel::default_srdf(urdf), where a missing file means no
  /// exemptions.
  std::filesystem::path srdf;
  /// Folders where `package://NAME/rest` meshes are looked for, in order (the ROS convention):
  /// DIR/NAME/rest, DIR/share/NAME/rest, and DIR/rest when DIR itself is called NAME. Relative
  /// mesh file names are relative to the URDF's folder, `file://` names absolute.
  std::vector<std::filesystem::path> package_paths;
};

/// Collision geometry of a chain (URDF `<collision>` cylinders, boxes, spheres and meshes) with
/// the pairs to check. A mesh (STL, DAE, OBJ, ... read with assimp, with its `scale`) becomes an
/// FCL BVH model (OBBRSS); a mesh that cannot be found becomes the link's bounding capsule (from
/// its origin to its farthest child joint, radius a quarter of that length, at least 0.03 m) and a
/// warning naming the link and the file (warnings()). Penetration depths of meshes come from their
/// vertices' convex hull (PairDistance::depth_estimated). Immutable after Load(); every query is const and safe to run concurrently from any number
/// of threads (per-call FCL requests, thread_local scratch, no shared mutable state). Cheap to copy
/// (shares the immutable data). Pairs settled by bounding capsules (FCL's closed-form capsule
/// distance) allocate nothing; a pair that needs FCL's GJK (~7 µs) or EPA (penetration, ~50 µs)
/// allocates inside FCL 0.7, which builds its libccd shapes on the heap.
///
/// Checked pairs: every arm link (one that moves with q) against every static body (the root link,
/// the DS body, and links fixed to it), and arm link against arm link unless they are adjacent
/// (parent/child in the URDF, neighbours through links without collision geometry such as a
/// vendor's offset or flange frames, as MoveIt's setup assistant finds them adjacent, or through
/// zero-length links such as a wrist between intersecting axes) or ride on the same joint frame;
/// minus the SRDF's disable_collisions pairs.
class ClearanceModel {
 public:
  /// Loads the collision geometry of chain.links() (and of the root link) from urdf, the file the
  /// chain came from, and the allowed-collision list from srdf. Default srdf "": default_srdf(urdf),
  /// where a missing file means no exemptions. Keeps its own copy of the chain.
  /// Throws ModelError naming the file and element for: a URDF that does not hold the chain's
  /// links, a mesh file that exists but cannot be read, a non-positive or non-finite size, an explicitly named srdf that does not exist, malformed SRDF XML, an SRDF
  /// whose root is not `<robot>` or names another robot, a disable_collisions entry without link1
  /// or link2 or naming a link the URDF does not have, and `<disable_default_collisions>` /
  /// `<enable_collisions>` (not supported).
  static ClearanceModel Load(const KinematicChain& chain, const std::filesystem::path& urdf,
                             const std::filesystem::path& srdf = {});
  /// The same with the mesh search folders of options.
  static ClearanceModel Load(const KinematicChain& chain, const std::filesystem::path& urdf,
                             const ClearanceOptions& options);

  /// MoveIt's convention: `<stem>.srdf` beside the URDF (models/arm.urdf -> models/arm.srdf).
  static std::filesystem::path default_srdf(const std::filesystem::path& urdf);

  /// Smallest signed distance over the checked pairs at q (dof() values, rad / m), in m; +inf when
  /// there are no pairs. which, when given, receives that pair and its witness points (root frame).
  /// Exact distances (FCL GJK, tolerance 1e-12 m; signed distance where pairs penetrate); pairs whose
  /// bounding capsules are already farther than the best so far are not refined.
  /// Throws std::invalid_argument when some q_i is not finite.
  double min_clearance(const double* q, ClearancePair* which = nullptr) const;

  /// Every checked pair's signed distance and witness points at q (dof() values), in pairs() order,
  /// into *out (resized to pairs().size(); no allocation once it has that capacity). For the IK's
  /// inequality constraints distance_m >= clearance. exact_below_m, m, default +inf (all exact):
  /// a pair whose bounding capsules are at least that far apart reports the capsule distance
  /// instead (PairDistance::bound_only; a lower bound of its distance, with its own witness points
  /// and exact gradient) and skips GJK, which costs about 7 µs a pair; pass a value well above the
  /// clearance (e.g. clearance + 0.05 m) when only the pairs that may become active matter.
  /// Throws std::invalid_argument for non-finite q or a NaN exact_below_m.
  void pair_distances(const double* q, std::vector<PairDistance>* out,
                      double exact_below_m = std::numeric_limits<double>::infinity()) const;

  /// Exact first derivative of d.distance_m with respect to q at q (dof() values): grad[i] =
  /// n̂ᵀ(J_a(p_a) − J_b(p_b)) column i, with the point Jacobians of the witness points on their
  /// bodies; grad points at dof() values, m/rad (m/m for prismatic joints). d must come from
  /// pair_distances() or min_clearance() at the same q. No allocation. Throws
  /// std::invalid_argument when d.pair is not an index into pairs().
  void distance_gradient(const double* q, const PairDistance& d, double* grad) const;

  /// True when every checked pair is at least clearance_m apart at q (dof() values): the same
  /// answer as min_clearance(q) >= clearance_m, but exits at the first pair closer than that and
  /// decides most pairs from bounding capsules (FCL closed-form capsule distance) without running
  /// GJK. clearance_m in m, default kDefaultClearanceM (0.02 m). The analysis' hot path.
  /// Throws std::invalid_argument when some q_i or clearance_m is not finite.
  bool is_clear(const double* q, double clearance_m = kDefaultClearanceM) const;

  /// Number of joint values every query reads from q.
  int dof() const;
  /// The checked pairs, in the order pair_distances() reports them.
  const std::vector<CheckedPair>& pairs() const;
  /// The SRDF's entries, as read (empty when there was no SRDF).
  const std::vector<AllowedCollision>& allowed_collisions() const;
  /// The SRDF that was read; empty when none was found.
  const std::filesystem::path& srdf_path() const;
  /// What Load() approximated, one line each (a mesh not found, replaced by a capsule).
  const std::vector<std::string>& warnings() const;

 private:
  explicit ClearanceModel(std::shared_ptr<const internal::ClearanceData> data);
  std::shared_ptr<const internal::ClearanceData> data_;
};

}  // namespace dockplan::solver
