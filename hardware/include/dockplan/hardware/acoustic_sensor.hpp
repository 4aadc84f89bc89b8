#pragma once
// A USBL-like acoustic positioning sensor (or, in dvl-ins mode, a DVL-aided INS) that turns the
// mock-up's ground truth into the navigation fixes the planner would see: at a fixed rate, with
// range and bearing noise, latency, dropouts and outliers; deterministic for a seed. Produces a
// hardware-side VehicleFix; the DDS edge converts it to msg::AuvState.

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dockplan/hardware/scenario.hpp"

namespace dockplan::hardware {

/// One navigation fix of the vehicle, in the DS frame.
struct VehicleFix {
  double measured_s = 0.0;    ///< when the ping measured the vehicle (the stamp), s
  double available_s = 0.0;   ///< when the fix reaches the navigation: measured + latency, s
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();     ///< grasp point, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< AUV body (FLU) in DS
  std::optional<Eigen::Vector3d> velocity_mps;  ///< measured velocity (dvl-ins only), m/s
  std::array<double, 36> covariance{};  ///< pose covariance, row-major (x y z rx ry rz), SI
  bool outlier = false;       ///< ground-truth tag for logs: this fix was corrupted on purpose
  std::string source;         ///< "usbl" or "dvl-ins"
};

/// The sensor. Call update() with the truth at every simulation step, time never decreasing.
class AcousticSensor {
 public:
  AcousticSensor(SensorConfig config, std::uint64_t seed);

  /// Pings at k / rate_hz (measuring the truth given at the first step at or after the ping) and
  /// returns the fixes that became available at or before truth.time_s, oldest first.
  std::vector<VehicleFix> update(const VehicleTruth& truth);

  const SensorConfig& config() const { return config_; }
  std::uint64_t pings() const { return pings_; }
  std::uint64_t dropouts() const { return dropouts_; }
  std::uint64_t outliers() const { return outliers_; }

 private:
  VehicleFix measure(const VehicleTruth& truth);

  SensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t pings_ = 0;
  std::uint64_t dropouts_ = 0;
  std::uint64_t outliers_ = 0;
  std::deque<VehicleFix> in_flight_;
};

}  // namespace dockplan::hardware
