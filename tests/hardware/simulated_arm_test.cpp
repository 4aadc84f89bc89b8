// The simulated arm: each preset's step response equals the analytic second-order response of its
// gains within 1 % of the step; saturation respected; same seed, same log bytes; anti-windup,
// encoder quantisation, the transport delay and bad configuration files.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "dockplan/hardware/config_error.hpp"
#include "dockplan/hardware/simulated_arm.hpp"

namespace dockplan::hardware {
namespace {

const std::filesystem::path kPidFile = std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "models/hitl_4dof.pid.yaml";

// Unit step response of q̈ + 2ζωq̇ + ω²q = ω²r from rest.
double second_order_step(double w, double zeta, double t) {
  if (zeta < 1.0) {
    const double wd = w * std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  }
  if (zeta == 1.0) return 1.0 - std::exp(-w * t) * (1.0 + w * t);
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double p1 = -w * (zeta - s), p2 = -w * (zeta + s);
  return 1.0 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2);
}

// An ideal sensor and no delay: the loop alone, on an axis whose limits the step never reaches.
SimulatedArmConfig ideal(SimulatedArmConfig config) {
  config.transport_delay_s = 0.0;
  config.encoder_noise_rad = 0.0;
  config.encoder_resolution_rad = 0.0;
  return config;
}

// Max |q(t) − analytic(t)| over 3 s after a step of `step` rad at t = 0, relative to the step.
double step_response_error(const SimulatedArmConfig& config, double step) {
  SimulatedArm arm({{"j", -1.0, 1.0, 1.0, 3.0}}, config);
  EXPECT_TRUE(arm.configure().ok());
  EXPECT_TRUE(arm.activate().ok());
  arm.position_command() = {step};
  EXPECT_TRUE(arm.write(0.0, 0.0).ok());
  const double w = config.gains.natural_frequency_rad_s(), zeta = config.gains.damping_ratio();
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * 0.001;
    EXPECT_TRUE(arm.read(t, 0.001).ok());
    worst = std::max(worst, std::abs(arm.true_position()[0] - step * second_order_step(w, zeta, t)));
  }
  EXPECT_EQ(arm.saturated_steps(), 0u) << "the step saturated: not a test of the linear loop";
  return worst / step;
}

TEST(SimulatedArm, StepResponseMatchesTheAnalyticSecondOrderResponseOfEachPreset) {
  for (const char* preset : {"conservative", "tuned"}) {
    const SimulatedArmConfig config = ideal(LoadSimulatedArmConfig(kPidFile, preset));
    EXPECT_EQ(config.gains.ki_per_s3, 0.0) << preset << ": a PID with ki > 0 is third order";
    // Small enough that kp·step stays below the actuator's acceleration limit.
    const double step = 0.5 * 3.0 * config.actuator_limit_scale / config.gains.kp_per_s2;
    const double error = step_response_error(config, step);
    RecordProperty(std::string(preset) + "_step_error", std::to_string(error));
    EXPECT_LT(error, 0.01) << preset;
    std::printf("%s: wn %.2f rad/s, zeta %.2f: max step-response error %.3f %% of the step\n", preset,
                config.gains.natural_frequency_rad_s(), config.gains.damping_ratio(), 100.0 * error);
  }
}

// A step the actuator cannot follow linearly: velocity and acceleration never exceed the drive's
// saturation, and the arm still arrives.
TEST(SimulatedArm, SaturationIsRespected) {
  const SimulatedArmConfig config = ideal(LoadSimulatedArmConfig(kPidFile, "tuned"));
  const AxisSpec axis{"j", -2.0, 2.0, 0.8, 2.0};
  SimulatedArm arm({axis}, config);
  ASSERT_TRUE(arm.configure().ok());
  ASSERT_TRUE(arm.activate().ok());
  arm.position_command() = {1.5};
  ASSERT_TRUE(arm.write(0.0, 0.0).ok());
  double v_peak = 0.0, a_peak = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ASSERT_TRUE(arm.read(k * 0.001, 0.001).ok());
    v_peak = std::max(v_peak, std::abs(arm.true_velocity()[0]));
    a_peak = std::max(a_peak, std::abs(arm.applied_acceleration()[0]));
  }
  EXPECT_GT(arm.saturated_steps(), 0u);
  EXPECT_LE(v_peak, axis.max_velocity * config.actuator_limit_scale + 1e-12);
  EXPECT_LE(a_peak, axis.max_acceleration * config.actuator_limit_scale + 1e-9);
  EXPECT_GT(v_peak, 0.99 * axis.max_velocity * config.actuator_limit_scale);  // it did saturate
  EXPECT_NEAR(arm.true_position()[0], 1.5, 1e-3);
}

std::string run_logged(std::uint64_t seed) {
  SimulatedArmConfig config = LoadSimulatedArmConfig(kPidFile, "tuned");
  config.seed = seed;
  config.encoder_noise_rad = 1e-3;
  SimulatedArm arm({{"j0", -2.0, 2.0, 0.8, 2.0}, {"j1", -2.0, 2.0, 0.8, 2.0}}, config);
  std::ostringstream log;
  arm.set_log(&log);
  EXPECT_TRUE(arm.configure().ok());
  EXPECT_TRUE(arm.activate().ok());
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.01;
    arm.position_command() = {0.3 * std::sin(t), -0.2 * t / 5.0};
    arm.velocity_command() = {0.3 * std::cos(t), -0.04};
    EXPECT_TRUE(arm.write(t, 0.01).ok());
    EXPECT_TRUE(arm.read(t + 0.01, 0.01).ok());
  }
  return log.str();
}

TEST(SimulatedArm, SameSeedSameLogBytes) {
  const std::string a = run_logged(7), b = run_logged(7), c = run_logged(8);
  EXPECT_GT(a.size(), 500u * 2u * 20u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // the noise matters: a seed that changed nothing would make the test vacuous
}

// A loop with an integrator, held against a target it cannot reach fast (saturated for seconds):
// the integral stays within its bound, so the overshoot is that of the bounded integral only.
TEST(SimulatedArm, AntiWindupBoundsTheIntegral) {
  SimulatedArmConfig config = ideal(LoadSimulatedArmConfig(kPidFile, "tuned"));
  config.gains.ki_per_s3 = 200.0;
  auto overshoot = [&](double limit) {
    config.gains.integral_limit_rad_s = limit;
    SimulatedArm arm({{"j", -3.0, 3.0, 0.5, 2.0}}, config);
    EXPECT_TRUE(arm.configure().ok());
    EXPECT_TRUE(arm.activate().ok());
    arm.position_command() = {2.0};
    EXPECT_TRUE(arm.write(0.0, 0.0).ok());
    double peak = 0.0;
    for (int k = 1; k <= 10000; ++k) {
      EXPECT_TRUE(arm.read(k * 0.001, 0.001).ok());
      peak = std::max(peak, arm.true_position()[0]);
    }
    EXPECT_NEAR(arm.true_position()[0], 2.0, 1e-3);
    return peak - 2.0;
  };
  const double bounded = overshoot(0.005);
  const double loose = overshoot(10.0);
  EXPECT_LT(bounded, 0.01);
  EXPECT_LT(bounded, loose);
}

TEST(SimulatedArm, EncoderQuantisesAndDelayDelays) {
  SimulatedArmConfig config = ideal(LoadSimulatedArmConfig(kPidFile, "tuned"));
  config.encoder_resolution_rad = 0.001;
  config.transport_delay_s = 0.05;
  SimulatedArm arm({{"j", -1.0, 1.0, 1.0, 3.0}}, config, {0.0123});
  ASSERT_TRUE(arm.configure().ok());
  EXPECT_DOUBLE_EQ(arm.position()[0], 0.012);
  ASSERT_TRUE(arm.activate().ok());
  arm.position_command() = {0.2};
  ASSERT_TRUE(arm.write(0.0, 0.0).ok());
  ASSERT_TRUE(arm.read(0.049, 0.049).ok());
  // The command has not arrived yet: only the 0.3 mrad quantisation error moves the loop.
  EXPECT_LT(std::abs(arm.true_velocity()[0]), 0.005);
  ASSERT_TRUE(arm.read(0.06, 0.011).ok());
  EXPECT_GT(arm.true_velocity()[0], 0.02);
  const double q = arm.position()[0];
  EXPECT_NEAR(q / 0.001, std::round(q / 0.001), 1e-9);
  EXPECT_EQ(arm.read(0.01, 0.0).code, ResultCode::kError);  // time went backwards
}

TEST(SimulatedArm, BadConfigIsRejectedByName) {
  const auto dir = std::filesystem::temp_directory_path() / ("dockplan-arm-config-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto rejects = [&](const std::string& text, const std::string& preset, const std::string& expected) {
    const auto file = dir / "arm.yaml";
    std::ofstream(file) << text;
    try {
      LoadSimulatedArmConfig(file, preset);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_NE(what.find("arm.yaml"), std::string::npos) << what;
    }
  };
  const std::string gains = "presets: {tuned: {kp_per_s2: 100, kd_per_s: 20}}\n";
  rejects(gains + "preset: tuned\nactuator: {step_s: 0.01}\n", "", "actuator.step_s = 0.01");
  rejects(gains + "preset: tuned\nactuator: {stepsize_s: 0.001}\n", "", "actuator.stepsize_s: unknown key");
  rejects(gains + "preset: fast\n", "", "preset = fast: unknown preset (known: tuned)");
  rejects("presets: {tuned: {kp_per_s2: -1, kd_per_s: 20}}\npreset: tuned\n", "", "presets.tuned.kp_per_s2 = -1");
  rejects("presets: {tuned: {kp_per_s2: 1, kd_per_s: x}}\npreset: tuned\n", "", "presets.tuned.kd_per_s = x");
  rejects(gains + "preset: tuned\n", "slow", "preset = slow");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dockplan::hardware
