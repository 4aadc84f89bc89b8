#pragma once
// A serial kinematic chain between a root link and a tip link of a URDF, with forward kinematics
// for any scalar type (double, ceres::Jet) and the analytic geometric Jacobian.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dockplan/solver/kinematics/joint.hpp"

namespace dockplan::solver {

/// Most movable joints a chain may have. Fixed-capacity vectors below never touch the heap.
inline constexpr int kMaxDof = 16;

/// Joint positions (or velocities, ...) of a chain: up to kMaxDof entries, no heap allocation.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;

/// Geometric Jacobian in the root frame: rows 0-2 map q̇ to the tip's linear velocity (m/s),
/// rows 3-5 to its angular velocity (rad/s); one column per movable joint.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxDof>;

/// Pose of the tip T in the root R for scalar type T_: rotation R_RT and position p_RT (m).
template <typename Scalar>
struct TipPose {
  Eigen::Matrix<Scalar, 3, 3> R_RT;
  Eigen::Matrix<Scalar, 3, 1> p_RT;
};

/// A link that moves with the chain: it rides rigidly on the child frame of movable joint `joint`
/// (-1: on the root link), at pose X_JL in that frame. Includes the chain's links and every link
/// attached to one of them by fixed joints only (sensors, tool flanges).
struct ChainLink {
  std::string name;
  int joint = -1;
  Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();
};

/// What to load from a URDF. Empty names pick the defaults documented at each field.
struct ChainOptions {
  /// Root link of the chain. Default "": the URDF's root link.
  std::string root_link;
  /// Tip link of the chain (the TCP). Default "": the only leaf link below the root; an error when
  /// there are several.
  std::string tip_link;
  /// MoveIt limits file; its limits override the URDF's. Default "": find_joint_limits_yaml()
  /// beside the URDF, and none when there is none there (then the chain has no acceleration
  /// limits, see KinematicChain::has_acceleration_limits()).
  std::filesystem::path joint_limits_yaml;
};

/// A validated serial chain: every movable joint has a unit axis and a finite, positive velocity
/// limit; revolute and prismatic joints have lower <= upper; acceleration limits are finite and
/// positive, or NaN for "not given" (a URDF without a limits file). Immutable after load.
class KinematicChain {
 public:
  /// Loads the chain from root to tip of a URDF file. Limits: the limits file's where it gives
  /// them, else the URDF's. Throws ModelError (one line naming the file and element) for a missing
  /// or malformed file, an unknown root or tip, a tip not below the root, a joint with no velocity
  /// or position limit from either file, a zero axis, an unsupported joint type or more than
  /// kMaxDof joints.
  static KinematicChain FromUrdfFile(const std::filesystem::path& urdf,
                                     const ChainOptions& options = {});

  /// Builds a chain from already-validated parts; throws std::invalid_argument when an invariant
  /// of the class comment does not hold. X_LT is the pose of the tip in the last joint's frame.
  KinematicChain(std::string model_name, std::string root_link, std::string tip_link,
                 std::vector<Joint> joints, const Eigen::Isometry3d& X_LT,
                 std::vector<ChainLink> links = {}, std::filesystem::path limits_file = {});

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  const std::string& model_name() const { return model_name_; }
  const std::string& root_link() const { return root_link_; }
  const std::string& tip_link() const { return tip_link_; }
  /// The joint_limits.yaml the limits came from; empty when the URDF alone gave them.
  const std::filesystem::path& limits_file() const { return limits_file_; }
  /// True when every joint has an acceleration limit.
  bool has_acceleration_limits() const;
  /// Throws ModelError naming the first joint without an acceleration limit, what needs it
  /// (needed_for, e.g. "motion") and where to give it. Nothing when every joint has one.
  void require_acceleration_limits(const std::string& needed_for) const;
  /// Links fixed to the root (ChainLink::joint == -1), in chain order: the candidates for a
  /// reference link.
  std::vector<std::string> fixed_links() const;
  /// Pose of the tip in the frame of the last movable joint.
  const Eigen::Isometry3d& X_LT() const { return X_LT_; }

  /// Links that move with the chain (see ChainLink), root first, in chain order.
  const std::vector<ChainLink>& links() const { return links_; }
  /// The link called name, or nullptr.
  const ChainLink* find_link(const std::string& name) const;
  /// Pose in the root of a link fixed to the root (ChainLink::joint == -1), e.g. the DS reference
  /// link base_link. Throws std::invalid_argument when the link is unknown or moves with q.
  Eigen::Isometry3d X_R_fixed(const std::string& link) const;

  /// X_RJ[i]: pose in the root of joint i's child frame (after its motion) at q; X_RJ points at
  /// dof() transforms. A link's pose is X_RJ[link.joint] * link.X_JL. No allocation.
  void joint_frames(const double* q, Eigen::Isometry3d* X_RJ) const;

  /// Lower and upper position limits and velocity / acceleration limits as vectors.
  JointVector lower_limits() const;
  JointVector upper_limits() const;
  JointVector velocity_limits() const;
  JointVector acceleration_limits() const;
  /// True when every q_i is within its position limits (false for NaN).
  bool within_limits(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Forward kinematics for any scalar (double, ceres::Jet, ...): q points at dof() values.
  /// No allocation; the hot path of every solver.
  template <typename Scalar>
  TipPose<Scalar> tip_pose(const Scalar* q) const;

  /// X_RT: pose of the tip in the root. Throws std::invalid_argument when q.size() != dof().
  Eigen::Isometry3d X_RT(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Geometric Jacobian at q (dof() values) into J, sized 6 x dof(). No allocation.
  void jacobian(const double* q, Jacobian* J) const;
  /// Tip pose and geometric Jacobian at q in one walk of the chain (what Newton-type solvers
  /// need at every iteration). No allocation.
  void pose_and_jacobian(const double* q, TipPose<double>* pose, Jacobian* J) const;
  /// Geometric Jacobian at q. Throws std::invalid_argument when q.size() != dof().
  Jacobian jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  void check_size(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  std::string model_name_;
  std::string root_link_;
  std::string tip_link_;
  std::filesystem::path limits_file_;
  std::vector<Joint> joints_;
  // What tip_pose() needs of each joint, laid out for the hot loop: the fixed offset, whether it
  // rotates at all (all-zero rpy is the common case and skips a product), and the axis class
  // (a principal axis rotates two columns instead of a full 3x3 product).
  struct Segment {
    Eigen::Matrix3d R_PJ;
    Eigen::Vector3d p_PJ;
    Eigen::Vector3d axis;
    bool rotates = false;
    bool prismatic = false;
    int principal = -1;  // 0, 1, 2 for ±x, ±y, ±z; -1 for a general axis
    double sign = 1.0;   // -1 when the axis is a negative principal axis
  };
  std::vector<Segment> segments_;
  // R <- R * rotation of a revolute segment by angle.
  static void rotate(const Segment& g, double angle, Eigen::Matrix3d* R);
  Eigen::Isometry3d X_LT_;
  bool tip_rotates_ = false;
  std::vector<ChainLink> links_;
};

namespace internal {
// Rotation by angle about a unit axis (Rodrigues), for any scalar.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> axis_rotation(const Eigen::Vector3d& axis, const Scalar& angle) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(angle);
  const Scalar s = sin(angle);
  const Scalar t = Scalar(1.0) - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix<Scalar, 3, 3> R;
  R << t * (x * x) + c, t * (x * y) - s * z, t * (x * z) + s * y,  //
      t * (x * y) + s * z, t * (y * y) + c, t * (y * z) - s * x,   //
      t * (x * z) - s * y, t * (y * z) + s * x, t * (z * z) + c;
  return R;
}
}  // namespace internal

// R <- R * Rot(axis_k, angle) for a principal axis k, as two column updates.
namespace internal {
template <typename Scalar>
void rotate_about_principal(Eigen::Matrix<Scalar, 3, 3>& R, int k, const Scalar& c,
                            const Scalar& s) {
  const int a = (k + 1) % 3;
  const int b = (k + 2) % 3;
  const Eigen::Matrix<Scalar, 3, 1> col_a = R.col(a);
  R.col(a) = c * col_a + s * R.col(b);
  R.col(b) = c * R.col(b) - s * col_a;
}
}  // namespace internal

template <typename Scalar>
TipPose<Scalar> KinematicChain::tip_pose(const Scalar* q) const {
  using std::cos;
  using std::sin;
  Eigen::Matrix<Scalar, 3, 3> R = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Eigen::Matrix<Scalar, 3, 1> p = Eigen::Matrix<Scalar, 3, 1>::Zero();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& g = segments_[i];
    p += R * g.p_PJ.cast<Scalar>();
    if (g.rotates) R = (R * g.R_PJ.cast<Scalar>()).eval();
    if (g.prismatic) {
      p += R * (g.axis.cast<Scalar>() * q[i]);
    } else if (g.principal >= 0) {
      const Scalar angle = g.sign * q[i];
      internal::rotate_about_principal(R, g.principal, Scalar(cos(angle)), Scalar(sin(angle)));
    } else {
      R = (R * internal::axis_rotation(g.axis, q[i])).eval();
    }
  }
  p += R * X_LT_.translation().cast<Scalar>();
  if (tip_rotates_) R = (R * X_LT_.linear().cast<Scalar>()).eval();
  return {R, p};
}

}  // namespace dockplan::solver
