#pragma once
// A lab docking scenario (the paper's basin test, Section V): the straight path along which the
// gantry drives the AUV mock-up at a fixed heading, with a lateral drift and an optional sway, the
// gantry's axes, the acoustic sensor that reports the mock-up's pose, and how long to run.
// Loaded from YAML with units in the key names; SI here.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dockplan::hardware {

/// The path of the mock-up's grasp point in the DS frame (docs/design.md "Words", "Frames"):
///   p(t) = ref + u(t)·h + v0·w + s(t)·d,  s(t) = −start_distance + approach_speed·t,
///   u(t) = u0 + lateral_velocity·max(0, t − drift_start) + sway_amplitude·sin(2πt / sway_period).
struct VehiclePath {
  double heading_rad = 0.0;          ///< travel direction ψ, rad (heading_deg in the file)
  double pitch_rad = 0.0;            ///< travel direction θ, rad (pitch_deg), |θ| < 90°
  double approach_speed_mps = 0.1;   ///< along d, m/s (> 0) [0.1]
  double lateral_velocity_mps = 0.0; ///< drift along h, m/s [0]
  /// The drift starts here, s (>= 0) [0]: a fast drift that began at t = 0 would start the
  /// mock-up beyond the gantry's axes.
  double drift_start_s = 0.0;
  Eigen::Vector2d start_offset_m = Eigen::Vector2d::Zero();  ///< (u0, v0) at t = 0, m [0, 0]
  double start_distance_m = 2.0;     ///< distance before the reference point at t = 0, m (> 0) [2]
  double sway_amplitude_m = 0.0;     ///< sinusoidal sway along h, m (>= 0) [0]
  double sway_period_s = 10.0;       ///< its period, s (> 0) [10]
};

/// The gantry's three linear axes x, y, z in the DS frame (its zero is the DS origin).
struct GantryConfig {
  std::array<double, 3> lower_m{-4.0, -2.0, -1.0};  ///< [-4, -2, -1]
  std::array<double, 3> upper_m{4.0, 2.0, 1.0};     ///< [4, 2, 1]
  double max_velocity_mps = 0.6;                    ///< every axis, m/s [0.6]
  double max_acceleration_mps2 = 1.0;               ///< every axis, m/s² [1]
};

/// The acoustic positioning the vehicle's state comes from; defaults in brackets (Stonefish's
/// USBL sensor's figures).
struct SensorConfig {
  enum class Mode {
    kUsbl,    ///< position only, from range and bearing to a transducer on the DS
    kDvlIns,  ///< a DVL-aided INS: position and velocity, at a higher rate
  };
  Mode mode = Mode::kUsbl;              ///< [usbl]
  double rate_hz = 1.0;                 ///< fixes per second, (0, 100] [1; 10 for dvl-ins]
  double range_noise_m = 0.05;          ///< range noise, standard deviation, m [0.05]
  double bearing_noise_rad = 0.0034907; ///< azimuth and elevation noise, std dev, rad [0.2°]
  double latency_s = 0.1;               ///< measurement → available, s (>= 0) [0.1]
  double dropout_probability = 0.0;     ///< a ping yields no fix, [0, 1) [0]
  double outlier_probability = 0.0;     ///< a fix is displaced by outlier_offset_m, [0, 1) [0]
  double outlier_offset_m = 1.0;        ///< how far an outlier is off, m (> 0) [1]
  double velocity_noise_mps = 0.01;     ///< dvl-ins velocity noise, std dev, m/s [0.01]
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< transducer in the DS frame, m [0]
};
const char* to_string(SensorConfig::Mode mode);

/// A validated scenario; load_scenario() checks every field.
struct Scenario {
  std::string name;                 ///< [file stem]
  std::filesystem::path file;       ///< where it was loaded from ("" when built in code)
  /// The arm, relative to the scenario file; empty: the caller's default [""].
  std::filesystem::path model;
  /// The study whose analysis the planner serves, relative to the file; empty: default [""].
  std::filesystem::path study;
  double duration_s = 60.0;         ///< time limit of the run, s, (0, 3600] [60]
  /// The DS reference point (path origin) in the DS frame, m; unset: the model's reference link.
  std::optional<Eigen::Vector3d> reference_point_m;
  /// Where the arm starts, rad (arm_start_deg in the file, chain order); empty: every joint at 0
  /// clamped into its limits [empty].
  std::vector<double> arm_start_rad;
  VehiclePath path;
  GantryConfig gantry;
  SensorConfig sensor;
  std::uint64_t seed = 1;           ///< sensor noise, dropouts, outliers (std::mt19937_64) [1]
};

/// Reads and validates a scenario file. YAML keys (all optional but path.heading_deg):
///   name: hitl_lateral
///   model: ../hitl_4dof.urdf
///   study: ../studies/hitl.yaml
///   duration_s: 40
///   reference_point_m: [0.15, 0, 0]
///   arm_start_deg: [0, 60, -110, 0]
///   seed: 1
///   path: {heading_deg: 180, pitch_deg: 0, approach_speed_mps: 0.1, lateral_velocity_mps: 0.05,
///          drift_start_s: 0, start_offset_m: [-0.2, 0], start_distance_m: 3, sway_amplitude_m: 0, sway_period_s: 10}
///   gantry: {lower_m: [-4, -2, -1], upper_m: [4, 2, 1], max_velocity_mps: 0.6,
///            max_acceleration_mps2: 1}
///   sensor: {mode: usbl, rate_hz: 1, range_noise_m: 0.05, bearing_noise_deg: 0.2, latency_s: 0.1,
///            dropout_probability: 0, outlier_probability: 0, outlier_offset_m: 1,
///            velocity_noise_mps: 0.01, position_m: [0, 0, 0]}
/// Throws ConfigError naming the file, the key and the value for a missing file, bad YAML, an
/// unknown key, a wrong type or an out-of-range value.
Scenario LoadScenario(const std::filesystem::path& file);

/// Throws ConfigError naming the field when a built-in-code scenario violates a documented range.
void Validate(const Scenario& scenario);

/// Where the mock-up is meant to be at one time: grasp point, velocity, acceleration (DS frame),
/// and the AUV body frame (FLU) in the DS frame.
struct VehicleTruth {
  double time_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// The travel direction d, the projection-plane basis h, w, and the body frame of a direction.
struct PathFrame {
  Eigen::Vector3d d, h, w;
  Eigen::Quaterniond body;  ///< x = d, y = h, z = x × y (roll 0)
};
PathFrame MakePathFrame(double heading_rad, double pitch_rad);

/// The path's ground truth at time t (s) from the reference point ref (DS frame, m).
VehicleTruth PathTruth(const VehiclePath& path, const Eigen::Vector3d& ref, double t);

}  // namespace dockplan::hardware
