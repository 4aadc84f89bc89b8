#pragma once
// The geometry of approach paths (docs/design.md "Words", "Frames and conventions"): travel direction,
// projection-plane basis, AUV body frame and the docked TCP (grasp) frame, all in the DS frame.

#include <Eigen/Core>

namespace dockplan::solver {

/// d = (cos θ cos ψ, cos θ sin ψ, sin θ) for heading ψ and pitch θ (rad), unchecked: for
/// comparing directions (nearest analysed direction), where a vertical d is a fine answer.
Eigen::Vector3d travel_direction(double heading_rad, double pitch_rad);

/// The angle between two unit travel directions, rad in [0, π].
double angle_between(const Eigen::Vector3d& d_a, const Eigen::Vector3d& d_b);

/// An AUV's direction of travel in the DS frame: heading ψ (rad, about z, ψ = π comes straight at
/// an arm on the +x side) and pitch θ (rad, θ > 0 ascends). Valid by construction: both finite,
/// |ψ| <= 2π, |θ| < π/2 (at ±π/2 the projection-plane basis is undefined).
class ApproachDirection {
 public:
  /// Throws std::invalid_argument naming `heading` or `pitch` and the bad value (rad).
  ApproachDirection(double heading_rad, double pitch_rad);
  /// The same from degrees, as CLI flags and study files give them; errors name `heading_deg`
  /// or `pitch_deg`.
  static ApproachDirection FromDegrees(double heading_deg, double pitch_deg);

  double heading() const { return heading_; }
  double pitch() const { return pitch_; }
  /// d = (cos θ cos ψ, cos θ sin ψ, sin θ): unit travel direction.
  const Eigen::Vector3d& d() const { return d_; }
  /// h = normalise(ẑ × d): horizontal, to the vehicle's left.
  const Eigen::Vector3d& h() const { return h_; }
  /// w = d × h: completes the projection-plane basis (up-ish).
  const Eigen::Vector3d& w() const { return w_; }

  /// R_DB: AUV body frame (FLU) in the DS frame, rolled by roll_rad about its x axis.
  Eigen::Matrix3d R_DB(double roll_rad = 0.0) const;
  /// R_DG: docked TCP frame = body frame rotated π about its z axis (gripper x faces the vehicle).
  Eigen::Matrix3d R_DG(double roll_rad = 0.0) const;

 private:
  double heading_;
  double pitch_;
  Eigen::Vector3d d_;
  Eigen::Vector3d h_;
  Eigen::Vector3d w_;
};

/// An approach path: the line p_DR + u·h + v·w + s·d, s free, with offsets u, v (m) on the
/// projection plane through the DS reference point p_DR. Offsets must be finite.
class ApproachPath {
 public:
  /// Throws std::invalid_argument naming `u`, `v` or `reference_point` when not finite.
  ApproachPath(const ApproachDirection& direction, double u_m, double v_m,
               const Eigen::Vector3d& p_DR);

  const ApproachDirection& direction() const { return direction_; }
  double u() const { return u_; }
  double v() const { return v_; }
  /// The projected point: where the path crosses the projection plane (s = 0), DS frame.
  const Eigen::Vector3d& p_DP() const { return p_DP_; }
  /// The point at along-path parameter s (m), DS frame.
  Eigen::Vector3d point(double s_m) const { return p_DP_ + s_m * direction_.d(); }

 private:
  ApproachDirection direction_;
  double u_;
  double v_;
  Eigen::Vector3d p_DP_;
};

/// The vehicle attitude a grasp frame belongs to: direction.R_DG(roll_rad) equals it.
struct GraspAttitude {
  ApproachDirection direction;
  double roll_rad;  ///< in (-π, π]
};

/// Inverts ApproachDirection::R_DG(roll): the one inversion of the grasp frame (undo the half
/// turn about z, read the travel direction off x and the roll off the projection-plane basis).
/// Throws std::invalid_argument (`pitch`) when the frame's travel direction is vertical.
GraspAttitude attitude_of_grasp(const Eigen::Matrix3d& R_DG);

/// The approach a grasp frame belongs to: the vehicle attitude whose grasp frame is R_DG and the
/// path through p_DG (offsets u, v and along-path s relative to the reference point p_DR).
struct GraspedPath {
  ApproachDirection direction;
  double roll_rad;
  double u_m;
  double v_m;
  double s_m;
};

/// Inverts R_DG(roll) (attitude_of_grasp) and ApproachPath::point(s): throws std::invalid_argument (`pitch`) when the
/// frame's travel direction is vertical.
GraspedPath path_of_grasp(const Eigen::Matrix3d& R_DG, const Eigen::Vector3d& p_DG,
                          const Eigen::Vector3d& p_DR);

}  // namespace dockplan::solver
