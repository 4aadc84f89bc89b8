#pragma once
// AUV state intake: the vehicle's navigation samples as the planner sees them,
// and their validation. A rejected sample is counted and named, and never reaches the estimator.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dockplan::planner::docking {

/// One navigation sample of the AUV: pose of its body frame (FLU) in the DS frame and velocity in
/// the DS frame, SI. Field names are what rejection messages name.
struct VehicleStateSample {
  double stamp_s = 0.0;  ///< when it was measured, s, on the controller's clock
  std::string source;    ///< navigation source ("usbl", "dvl-ins", "gantry"); stamps per source
  Eigen::Vector3d p_DV = Eigen::Vector3d::Zero();  ///< body origin (= grasp point), DS frame, m
  Eigen::Quaterniond q_DV = Eigen::Quaterniond::Identity();  ///< attitude as received
  Eigen::Vector3d v_DV_mps = Eigen::Vector3d::Zero();   ///< velocity, DS frame, m/s
  Eigen::Vector3d omega_rps = Eigen::Vector3d::Zero();  ///< angular velocity, rad/s
  /// Pose covariance, row-major 6 x 6 over (x y z rx ry rz), m², m·rad, rad².
  std::array<double, 36> covariance{};
  /// The source measures velocity (a DVL-INS does, a USBL fix does not): only then does the
  /// estimator use v_DV_mps.
  bool has_velocity = false;
};

/// Why a sample was rejected.
enum class IntakeCode {
  kAccepted = 0,
  kNonFinite,           ///< a NaN or Inf field
  kBadQuaternion,       ///< | |q| − 1 | beyond the tolerance
  kStampNotIncreasing,  ///< not after the previous sample of the same source
  kTooFast,             ///< speed above the configured bound
  kBadCovariance,       ///< not symmetric, or a negative diagonal entry
  kTooManySources,      ///< more distinct sources than IntakeOptions::max_sources
};
std::string_view to_string(IntakeCode code);

/// The verdict on one sample: kAccepted, or the code and a message naming the field and the
/// value, e.g. "covariance[7] = -0.1: diagonal must be >= 0".
struct IntakeResult {
  IntakeCode code = IntakeCode::kAccepted;
  std::string message;
  bool accepted() const { return code == IntakeCode::kAccepted; }
};

/// Settings of StateIntake; defaults in brackets.
struct IntakeOptions {
  double max_speed_mps = 3.0;  ///< largest plausible |v_DV|, m/s [3]
  /// Largest | |q| − 1 | that is renormalised rather than rejected [1e-3].
  double quaternion_tolerance = 1e-3;
  /// Largest |C_ij − C_ji| accepted as symmetric, relative to max(1, |C_ij|) [1e-9].
  double covariance_symmetry_tolerance = 1e-9;
  /// Most distinct sources tracked for per-source stamp order [8].
  int max_sources = 8;
};

/// Validates samples: finite fields, unit quaternion (renormalised within the tolerance), stamps
/// strictly increasing per source, speed below the bound, covariance symmetric with a
/// non-negative diagonal. Not thread-safe (the controller serialises its callers); counts are.
class StateIntake {
 public:
  /// Throws std::invalid_argument naming the option for a non-positive or non-finite bound.
  explicit StateIntake(const IntakeOptions& options = {});

  /// Checks *sample; an accepted one has its quaternion renormalised and advances its source's
  /// stamp. A rejected one changes nothing but the rejection count.
  IntakeResult check(VehicleStateSample* sample);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }
  /// Forgets the per-source stamps (a new docking run may restart a simulator's clock).
  void reset_sources();
  const IntakeOptions& options() const { return options_; }

 private:
  IntakeResult reject(IntakeCode code, std::string message);
  int source_slot(const std::string& source);

  IntakeOptions options_;
  struct SourceStamp {
    std::string source;
    double stamp_s = 0.0;
  };
  std::array<SourceStamp, 16> sources_{};
  int source_count_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace dockplan::planner::docking
