#include "dockplan/solver/kinematics/approach_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace dockplan::solver {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Closest a pitch may come to ±90°: below this cos θ, ẑ × d is too short to normalise reliably.
constexpr double kMinCosPitch = 1e-6;

[[noreturn]] void reject(const std::string& field, double value, const std::string& why) {
  std::ostringstream message;
  message << field << " = " << value << ": " << why;
  throw std::invalid_argument(message.str());
}

}  // namespace

Eigen::Vector3d travel_direction(double heading_rad, double pitch_rad) {
  const double cp = std::cos(pitch_rad);
  return {cp * std::cos(heading_rad), cp * std::sin(heading_rad), std::sin(pitch_rad)};
}

double angle_between(const Eigen::Vector3d& d_a, const Eigen::Vector3d& d_b) {
  return std::acos(std::clamp(d_a.dot(d_b), -1.0, 1.0));
}

ApproachDirection::ApproachDirection(double heading_rad, double pitch_rad)
    : heading_(heading_rad), pitch_(pitch_rad) {
  if (!std::isfinite(heading_rad) || std::abs(heading_rad) > 2.0 * std::numbers::pi) {
    reject("heading", heading_rad, "must be finite and within [-2π, 2π] rad");
  }
  if (!std::isfinite(pitch_rad) || std::cos(pitch_rad) < kMinCosPitch) {
    reject("pitch", pitch_rad, "must be finite and strictly within (-π/2, π/2) rad");
  }
  d_ = travel_direction(heading_rad, pitch_rad);
  h_ = Eigen::Vector3d::UnitZ().cross(d_).normalized();
  w_ = d_.cross(h_);
}

ApproachDirection ApproachDirection::FromDegrees(double heading_deg, double pitch_deg) {
  if (!std::isfinite(heading_deg) || std::abs(heading_deg) > 360.0) {
    reject("heading_deg", heading_deg, "must be finite and within [-360, 360]");
  }
  if (!std::isfinite(pitch_deg) || !(std::abs(pitch_deg) < 90.0) ||
      std::cos(pitch_deg * kDegree) < kMinCosPitch) {
    reject("pitch_deg", pitch_deg, "must be finite and strictly within (-90, 90)");
  }
  return ApproachDirection(heading_deg * kDegree, pitch_deg * kDegree);
}

Eigen::Matrix3d ApproachDirection::R_DB(double roll_rad) const {
  if (!std::isfinite(roll_rad)) reject("roll", roll_rad, "must be finite");
  Eigen::Matrix3d R;
  R.col(0) = d_;
  R.col(1) = h_;
  R.col(2) = d_.cross(h_);
  return R * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::Matrix3d ApproachDirection::R_DG(double roll_rad) const {
  return R_DB(roll_rad) *
         Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

ApproachPath::ApproachPath(const ApproachDirection& direction, double u_m, double v_m,
                           const Eigen::Vector3d& p_DR)
    : direction_(direction), u_(u_m), v_(v_m) {
  if (!std::isfinite(u_m)) reject("u", u_m, "offset must be finite (m)");
  if (!std::isfinite(v_m)) reject("v", v_m, "offset must be finite (m)");
  if (!p_DR.allFinite()) throw std::invalid_argument("reference_point: must be finite");
  p_DP_ = p_DR + u_m * direction.h() + v_m * direction.w();
}

GraspAttitude attitude_of_grasp(const Eigen::Matrix3d& R_DG) {
  const Eigen::Matrix3d R_DB =
      R_DG * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d d = R_DB.col(0);
  const ApproachDirection direction(std::atan2(d.y(), d.x()),
                                    std::asin(std::clamp(d.z(), -1.0, 1.0)));
  // R_DB = [d h w] Rx(φ): the body frame's y and z in the basis (h, w) give φ.
  Eigen::Matrix3d B;
  B << direction.d(), direction.h(), direction.w();
  const Eigen::Matrix3d roll = B.transpose() * R_DB;
  return {direction, std::atan2(roll(2, 1), roll(1, 1))};
}

GraspedPath path_of_grasp(const Eigen::Matrix3d& R_DG, const Eigen::Vector3d& p_DG,
                          const Eigen::Vector3d& p_DR) {
  const GraspAttitude attitude = attitude_of_grasp(R_DG);
  const ApproachDirection& direction = attitude.direction;
  const Eigen::Vector3d delta = p_DG - p_DR;
  return {direction, attitude.roll_rad, direction.h().dot(delta), direction.w().dot(delta),
          direction.d().dot(delta)};
}

}  // namespace dockplan::solver
