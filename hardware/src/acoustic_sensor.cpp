#include "dockplan/hardware/acoustic_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace dockplan::hardware {

AcousticSensor::AcousticSensor(SensorConfig config, std::uint64_t seed) : config_(std::move(config)), rng_(seed) {}

std::vector<VehicleFix> AcousticSensor::update(const VehicleTruth& truth) {
  // Pings are counted, not timed by summation, so their times never drift from k / rate.
  while (static_cast<double>(pings_) / config_.rate_hz <= truth.time_s + 1e-9) {
    ++pings_;
    if (uniform_(rng_) < config_.dropout_probability) {
      ++dropouts_;
      continue;
    }
    in_flight_.push_back(measure(truth));
  }
  std::vector<VehicleFix> out;
  while (!in_flight_.empty() && in_flight_.front().available_s <= truth.time_s + 1e-9) {
    out.push_back(std::move(in_flight_.front()));
    in_flight_.pop_front();
  }
  return out;
}

VehicleFix AcousticSensor::measure(const VehicleTruth& truth) {
  VehicleFix fix;
  fix.measured_s = truth.time_s;
  fix.available_s = truth.time_s + config_.latency_s;
  fix.orientation = truth.orientation;
  fix.source = to_string(config_.mode);
  // Range and bearing from the transducer: noise is spherical, so the cross-range error grows with
  // range as a real USBL's does.
  const Eigen::Vector3d rel = truth.position_m - config_.position_m;
  const double range = std::max(rel.norm(), 1e-6);
  const double azimuth = std::atan2(rel.y(), rel.x());
  const double elevation = std::asin(std::clamp(rel.z() / range, -1.0, 1.0));
  const double r = range + config_.range_noise_m * normal_(rng_);
  const double az = azimuth + config_.bearing_noise_rad * normal_(rng_);
  const double el = elevation + config_.bearing_noise_rad * normal_(rng_);
  fix.position_m = config_.position_m +
                   r * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  if (uniform_(rng_) < config_.outlier_probability) {
    // Multipath or a wrong reply: a fix off by outlier_offset_m in a random direction.
    Eigen::Vector3d direction(normal_(rng_), normal_(rng_), normal_(rng_));
    fix.position_m += config_.outlier_offset_m * direction.normalized();
    fix.outlier = true;
    ++outliers_;
  }
  if (config_.mode == SensorConfig::Mode::kDvlIns) {
    fix.velocity_mps = truth.velocity_mps + config_.velocity_noise_mps *
                                                Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  }
  const Eigen::Vector3d e = rel / range;
  const double cross = range * config_.bearing_noise_rad;
  const Eigen::Matrix3d P = config_.range_noise_m * config_.range_noise_m * e * e.transpose() +
                            cross * cross * (Eigen::Matrix3d::Identity() - e * e.transpose());
  fix.covariance.fill(0.0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) fix.covariance[static_cast<std::size_t>(6 * i + j)] = P(i, j);
    fix.covariance[static_cast<std::size_t>(6 * (i + 3) + i + 3)] = 1e-4;  // attitude: AHRS, ≈ 0.6°
  }
  return fix;
}

}  // namespace dockplan::hardware
