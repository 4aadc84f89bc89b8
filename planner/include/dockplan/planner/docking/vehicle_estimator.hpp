#pragma once
// Estimation: a constant-velocity Kalman filter of the AUV's position and
// velocity in the DS frame, tolerant of 1 Hz acoustic fixes with latency, dropouts and outliers.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dockplan::planner::docking {

struct VehicleStateSample;

/// Settings of VehicleEstimator; defaults in brackets.
struct EstimatorOptions {
  /// Power spectral density of the white acceleration driving the constant-velocity model,
  /// m²/s³ [0.01]: a current that changes the drift by ~0.1 m/s over 1 s. Larger follows changes
  /// faster and smooths less.
  double acceleration_psd = 0.01;
  /// Least standard deviation of a position fix, m [0.02]: the sample's covariance is floored at
  /// it, so a source claiming zero covariance cannot make the filter overconfident.
  double position_std_floor_m = 0.02;
  /// Standard deviation of a measured velocity (a DVL-INS sample), m/s [0.05]; the pose covariance
  /// of the sample says nothing about velocity.
  double velocity_std_mps = 0.05;
  /// Velocity uncertainty at the first fix of a source without velocity, m/s [1].
  double initial_velocity_std_mps = 1.0;
  /// Mahalanobis² gate on the position innovation [16.27 = χ²(3) at 99.9 %]: fixes beyond it are
  /// outliers, counted and skipped.
  double gate_chi2 = 16.27;
  /// Consecutive gated fixes after which the filter restarts at the latest one [3]: the vehicle
  /// really jumped (or the filter diverged), and a gate must not lock it out forever.
  int restart_after_gated = 3;
  /// Weight of a new sample in the running mean of the pipeline latency (receive − stamp) [0.1].
  double latency_smoothing = 0.1;
};

/// The filtered vehicle state at one time.
struct VehicleEstimate {
  bool valid = false;      ///< the filter has been initialised
  double stamp_s = 0.0;    ///< time of this estimate, s
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();    ///< body origin, DS frame, m
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();  ///< velocity, DS frame, m/s
  Eigen::Matrix3d P_pp = Eigen::Matrix3d::Zero();   ///< position covariance, m²
  Eigen::Matrix3d P_vv = Eigen::Matrix3d::Zero();   ///< velocity covariance, m²/s²
  double latency_s = 0.0;  ///< mean pipeline latency receive − stamp, s
};

/// What one update did.
enum class EstimatorUpdate { kInitialised, kUpdated, kGated, kRestarted };

/// The filter: state x = (p, v) in the DS frame, F = [I dt·I; 0 I], Q the white-acceleration
/// model. Samples older than the filter's time (another source's latency) are brought forward
/// along the estimated velocity with their covariance grown accordingly. Allocation-free; not
/// thread-safe (the control thread owns it).
class VehicleEstimator {
 public:
  /// Throws std::invalid_argument naming the option for a non-finite or non-positive setting.
  explicit VehicleEstimator(const EstimatorOptions& options = {});

  /// One validated sample (StateIntake accepted it), received at receive_time_s.
  EstimatorUpdate update(const VehicleStateSample& sample, double receive_time_s);

  /// The estimate extrapolated to t_s (covariance grown by the process noise); the filter's own
  /// estimate when t_s is not after it. Not valid before the first sample.
  VehicleEstimate predict(double t_s) const;
  /// Time of the newest sample the filter took, s.
  double stamp() const { return t_; }
  bool initialised() const { return initialised_; }
  /// Samples the filter has absorbed since its first (a velocity estimate needs two fixes).
  std::uint64_t updates() const { return updates_; }
  std::uint64_t gated() const { return gated_; }
  std::uint64_t restarts() const { return restarts_; }
  void reset();
  const EstimatorOptions& options() const { return options_; }

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  void initialise(const VehicleStateSample& sample, const Eigen::Matrix3d& R);
  void propagate(double dt, Vector6* x, Matrix6* P) const;

  EstimatorOptions options_;
  bool initialised_ = false;
  double t_ = 0.0;
  Vector6 x_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Zero();
  double latency_s_ = 0.0;
  int consecutive_gated_ = 0;
  std::uint64_t updates_ = 0;
  std::uint64_t gated_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace dockplan::planner::docking
