// Scenarios (the shipped one loads; bad keys and values rejected by name with the file), the path's
// ground truth, the simulated gantry following it within its limits, and the acoustic sensor:
// rate, latency, dropouts, outliers, noise, and determinism for a seed.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "dockplan/hardware/acoustic_sensor.hpp"
#include "dockplan/hardware/config_error.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "dockplan/hardware/simulated_gantry.hpp"

namespace dockplan::hardware {
namespace {

const std::filesystem::path kScenario =
    std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "models/scenarios/hitl_lateral.yaml";

TEST(Scenario, ShippedScenarioLoads) {
  const Scenario s = LoadScenario(kScenario);
  EXPECT_EQ(s.name, "hitl_lateral");
  EXPECT_NEAR(s.path.heading_rad, std::numbers::pi, 1e-12);
  EXPECT_TRUE(std::filesystem::exists(s.model)) << s.model;
  EXPECT_TRUE(std::filesystem::exists(s.study)) << s.study;
  EXPECT_EQ(s.sensor.mode, SensorConfig::Mode::kUsbl);
  EXPECT_DOUBLE_EQ(s.sensor.rate_hz, 1.0);
}

TEST(Scenario, BadKeysAndValuesAreRejectedByName) {
  const auto dir = std::filesystem::temp_directory_path() / ("dockplan-scenario-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto rejects = [&](const std::string& text, const std::string& expected) {
    const auto file = dir / "bad.yaml";
    std::ofstream(file) << text;
    try {
      LoadScenario(file);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    }
  };
  const std::string path = "path: {heading_deg: 180}\n";
  rejects("path: {heading_deg: 180, lateral_speed_mps: 0.1}\n", "path.lateral_speed_mps: unknown key");
  rejects(path + "duration: 10\n", "duration: unknown key");
  rejects(path + "sensor: {rate_hz: -1}\n", "sensor.rate_hz = -1: must be in (0, 100]");
  rejects(path + "sensor: {mode: sonar}\n", "sensor.mode = sonar");
  rejects(path + "sensor: {dropout_probability: 1.5}\n", "sensor.dropout_probability = 1.5");
  rejects("path: {heading_deg: 180, pitch_deg: 95}\n", "path.pitch_deg = 95");
  rejects("path: {heading_deg: 180, approach_speed_mps: abc}\n", "path.approach_speed_mps = abc: not a number");
  rejects("path: {heading_deg: 180, start_distance_m: 9}\n", "outside the gantry's axis limits");
  rejects("duration_s: 10\n", "path: missing");
  rejects("path: {heading_deg: 180, drift_start_s: -1}\n", "path.drift_start_s = -1: must be in [0, 3600]");
  rejects(path + "gantry: {lower_m: [0, 0]}\n", "gantry.lower_m: must be a list of 3 numbers");
  std::filesystem::remove_all(dir);
}

TEST(Scenario, PathTruthIsConsistent) {
  VehiclePath p;
  p.heading_rad = std::numbers::pi;
  p.lateral_velocity_mps = 0.05;
  p.sway_amplitude_m = 0.1;
  p.sway_period_s = 4.0;
  p.start_offset_m = {0.2, -0.1};
  const Eigen::Vector3d ref(0.15, 0.0, 0.0);
  const PathFrame f = MakePathFrame(p.heading_rad, p.pitch_rad);
  EXPECT_TRUE(f.h.isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));  // h = ẑ × d with d = -x
  const VehicleTruth a = PathTruth(p, ref, 1.0), b = PathTruth(p, ref, 1.0 + 1e-6);
  EXPECT_TRUE(((b.position_m - a.position_m) / 1e-6).isApprox(a.velocity_mps, 1e-5));
  EXPECT_TRUE(((b.velocity_mps - a.velocity_mps) / 1e-6).isApprox(a.acceleration_mps2, 1e-4));
  const VehicleTruth start = PathTruth(p, ref, 0.0);
  EXPECT_NEAR((start.position_m - ref).dot(f.d), -p.start_distance_m, 1e-12);
  EXPECT_NEAR((start.position_m - ref).dot(f.h), 0.2, 1e-12);
  EXPECT_NEAR((start.position_m - ref).dot(f.w), -0.1, 1e-12);
  EXPECT_TRUE((start.orientation * Eigen::Vector3d::UnitX()).isApprox(f.d, 1e-12));
}

// A drift that starts late: the offset holds until drift_start_s, then grows at the lateral speed.
TEST(Scenario, DriftStartsAtItsStartTime) {
  VehiclePath p;
  p.heading_rad = std::numbers::pi;
  p.lateral_velocity_mps = 0.3;
  p.drift_start_s = 4.0;
  p.start_offset_m = {0.1, 0.0};
  const Eigen::Vector3d ref(0.15, 0.0, 0.0);
  const PathFrame f = MakePathFrame(p.heading_rad, p.pitch_rad);
  const auto u = [&](double t) { return (PathTruth(p, ref, t).position_m - ref).dot(f.h); };
  EXPECT_NEAR(u(0.0), 0.1, 1e-12);
  EXPECT_NEAR(u(3.9), 0.1, 1e-12);
  EXPECT_NEAR(f.h.dot(PathTruth(p, ref, 3.9).velocity_mps), 0.0, 1e-12);
  EXPECT_NEAR(u(6.0), 0.1 + 0.3 * 2.0, 1e-12);
  EXPECT_NEAR(f.h.dot(PathTruth(p, ref, 6.0).velocity_mps), 0.3, 1e-12);
}

// The gantry follows the path closely and never leaves its axis limits, even when the path does.
TEST(SimulatedGantry, FollowsThePathWithinItsLimits) {
  Scenario s = LoadScenario(kScenario);
  s.path.lateral_velocity_mps = 0.2;  // drifts past the y limit (±2 m... set to 1 m below) in 40 s
  s.gantry.lower_m[1] = -1.0;
  s.gantry.upper_m[1] = 1.0;
  const Eigen::Vector3d ref(0.15, 0, 0);
  auto gantry = MakeSimulatedGantry(s.gantry, PathTruth(s.path, ref, 0.0).position_m);
  ASSERT_TRUE(gantry->configure().ok());
  ASSERT_TRUE(gantry->activate().ok());
  double worst_tracking = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    const double t = k * 0.001;
    const VehicleTruth truth = PathTruth(s.path, ref, t);
    for (int i = 0; i < 3; ++i) {
      gantry->position_command()[static_cast<std::size_t>(i)] =
          std::clamp(truth.position_m[i], s.gantry.lower_m[static_cast<std::size_t>(i)], s.gantry.upper_m[static_cast<std::size_t>(i)]);
      gantry->velocity_command()[static_cast<std::size_t>(i)] = truth.velocity_mps[i];
    }
    ASSERT_TRUE(gantry->write(t, 0.001).ok());
    ASSERT_TRUE(gantry->read(t, 0.001).ok());
    for (int i = 0; i < 3; ++i) {
      const double q = gantry->true_position()[static_cast<std::size_t>(i)];
      ASSERT_GE(q, s.gantry.lower_m[static_cast<std::size_t>(i)]);
      ASSERT_LE(q, s.gantry.upper_m[static_cast<std::size_t>(i)]);
    }
    if (t > 1.0 && t < 4.0) {  // after the start-up transient (a velocity step from rest)
      const Eigen::Vector3d p(gantry->true_position()[0], gantry->true_position()[1], gantry->true_position()[2]);
      worst_tracking = std::max(worst_tracking, (p - truth.position_m).norm());
    }
  }
  EXPECT_LT(worst_tracking, 0.005);
  EXPECT_NEAR(gantry->true_position()[1], -1.0, 1e-3);  // held at the limit (h = -y)
}

std::vector<VehicleFix> run_sensor(const SensorConfig& config, std::uint64_t seed, double duration_s) {
  AcousticSensor sensor(config, seed);
  VehiclePath p;
  p.heading_rad = std::numbers::pi;
  std::vector<VehicleFix> fixes;
  for (int k = 0; k <= static_cast<int>(duration_s * 1000.0); ++k) {
    const VehicleTruth truth = PathTruth(p, Eigen::Vector3d(0.15, 0, 0), k * 0.001);
    for (auto& fix : sensor.update(truth)) {
      EXPECT_LE(fix.available_s, truth.time_s + 1e-9);
      fixes.push_back(std::move(fix));
    }
  }
  return fixes;
}

TEST(AcousticSensor, RateLatencyAndDeterminism) {
  SensorConfig c;
  c.latency_s = 0.25;
  const auto fixes = run_sensor(c, 3, 10.0);
  ASSERT_EQ(fixes.size(), 10u);  // pings at 0..9 s arrive by 9.25 s; the 10 s ping is in flight
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_NEAR(fixes[i].measured_s, static_cast<double>(i), 1e-9);
    EXPECT_NEAR(fixes[i].available_s - fixes[i].measured_s, 0.25, 1e-9);
    EXPECT_FALSE(fixes[i].velocity_mps.has_value());
    EXPECT_EQ(fixes[i].source, "usbl");
  }
  const auto again = run_sensor(c, 3, 10.0), other = run_sensor(c, 4, 10.0);
  for (std::size_t i = 0; i < fixes.size(); ++i) EXPECT_EQ(fixes[i].position_m, again[i].position_m);
  EXPECT_NE(fixes[3].position_m, other[3].position_m);
}

TEST(AcousticSensor, NoiseDropoutsAndOutliersHaveTheirConfiguredRates) {
  SensorConfig c;
  c.mode = SensorConfig::Mode::kDvlIns;
  c.rate_hz = 10.0;
  c.latency_s = 0.0;
  c.range_noise_m = 0.02;
  c.bearing_noise_rad = 0.0;
  c.dropout_probability = 0.2;
  c.outlier_probability = 0.1;
  c.outlier_offset_m = 1.0;
  AcousticSensor sensor(c, 11);
  VehiclePath p;
  p.heading_rad = std::numbers::pi;
  const Eigen::Vector3d ref(0.15, 0, 0);
  int fixes = 0, outliers = 0;
  double range_error_sq = 0.0;
  int clean = 0;
  for (int k = 0; k < 200000; ++k) {
    const VehicleTruth truth = PathTruth(p, ref, k * 0.01 * 0.1);  // a slow clock: many pings
    for (const auto& fix : sensor.update(truth)) {
      ++fixes;
      ASSERT_TRUE(fix.velocity_mps.has_value());
      if (fix.outlier) {
        ++outliers;
        continue;
      }
      const VehicleTruth at = PathTruth(p, ref, fix.measured_s);
      const double e = fix.position_m.norm() - at.position_m.norm();
      range_error_sq += e * e;
      ++clean;
    }
  }
  const double pings = static_cast<double>(sensor.pings());
  EXPECT_NEAR(static_cast<double>(sensor.dropouts()) / pings, 0.2, 0.02);
  EXPECT_NEAR(static_cast<double>(outliers) / fixes, 0.1, 0.015);
  EXPECT_NEAR(std::sqrt(range_error_sq / clean), 0.02, 0.002);
}

}  // namespace
}  // namespace dockplan::hardware
