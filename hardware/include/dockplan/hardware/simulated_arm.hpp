#pragma once
// A simulated arm good enough to reproduce the paper's lab experiment (Fig. 8): per joint a
// position loop (PID with anti-windup) on an actuator that saturates in velocity and
// acceleration, behind a transport delay, measured by a quantised, noisy encoder. Fixed-step
// integration; bit-for-bit deterministic for a seed.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "dockplan/hardware/axis_device.hpp"

namespace dockplan::hardware {

/// Gains of one joint position loop. The loop commands the actuator's acceleration
///   a = kp·e + ki·∫e dt + kd·(v_ff − v),  e = q_ref − q_measured,  v_ff = v_ref or 0,
/// so with ki = 0 and no saturation each joint is the exact second-order system
///   q̈ + kd·q̇ + kp·q = kp·q_ref   (ωn = √kp, ζ = kd / (2√kp)).
struct PidGains {
  double kp_per_s2 = 0.0;             ///< proportional gain, 1/s² (rad/s² per rad) (> 0)
  double ki_per_s3 = 0.0;             ///< integral gain, 1/s³ (>= 0) [0]
  double kd_per_s = 0.0;              ///< derivative gain on velocity, 1/s (>= 0)
  double integral_limit_rad_s = 0.0;  ///< anti-windup bound on |∫e dt|, rad·s (>= 0) [0]
  bool velocity_feedforward = false;  ///< use the command's velocity as v_ff (else 0) [false]

  double natural_frequency_rad_s() const;  ///< √kp
  double damping_ratio() const;            ///< kd / (2√kp)
};

/// What the simulated arm is built from; defaults in brackets.
struct SimulatedArmConfig {
  std::string preset;                      ///< name of the PID preset in use ["" = custom gains]
  PidGains gains;                          ///< the loop gains of every joint
  double step_s = 0.001;                   ///< integration and loop step, s, in (0, 0.001] [0.001]
  double transport_delay_s = 0.0;          ///< command → loop delay, s, >= 0 [0]
  double encoder_resolution_rad = 0.0;     ///< encoder quantum, rad; 0: continuous [0]
  double encoder_noise_rad = 0.0;          ///< encoder noise, standard deviation, rad [0]
  /// The actuator saturates at this multiple of the axis's velocity and acceleration limits: the
  /// planner keeps its setpoints within the limits, so the loop has headroom to correct errors
  /// (>= 1) [1.5].
  double actuator_limit_scale = 1.5;
  std::uint64_t seed = 1;                  ///< encoder-noise seed (std::mt19937_64) [1]
};

/// Reads a simulated-arm file (e.g. models/hitl_4dof.pid.yaml):
///   preset: tuned                # the preset used unless `preset` below names another
///   presets:
///     conservative: {kp_per_s2: 9, kd_per_s: 6, ki_per_s3: 0, integral_limit_rad_s: 0.05,
///                    velocity_feedforward: false}
///     tuned: {...}
///   actuator: {step_s: 0.001, transport_delay_s: 0.01, encoder_resolution_rad: 1e-4,
///              encoder_noise_rad: 5e-5, actuator_limit_scale: 1.5, seed: 1}
/// preset, when not empty, overrides the file's choice. Throws ConfigError naming the file, the key
/// and the value for a missing file, bad YAML, an unknown key or preset, or an out-of-range value.
SimulatedArmConfig LoadSimulatedArmConfig(const std::filesystem::path& file, const std::string& preset = "");

/// Throws ConfigError naming the field and value when config violates a documented range.
void Validate(const SimulatedArmConfig& config);

/// The simulated arm device. read(time) integrates from the previous read up to time in fixed
/// steps (time is the simulation clock, s, from 0); write(time) queues the command, which reaches
/// the loop transport_delay_s later. Inactive, the loop holds the position it had when it was
/// configured or deactivated (brakes). Position limits are hard stops (velocity zeroed, counted).
class SimulatedArm : public AxisDevice {
 public:
  /// initial_position: axis order; empty: 0 clamped into each axis's limits. Throws
  /// ConfigError for a bad config, std::invalid_argument for a bad initial_position.
  SimulatedArm(std::vector<AxisSpec> axes, SimulatedArmConfig config,
               std::vector<double> initial_position = {});

  const SimulatedArmConfig& config() const { return config_; }
  /// Simulated time reached, s (a whole number of steps).
  double sim_time_s() const { return static_cast<double>(steps_) * config_.step_s; }
  /// Ground truth (not what the encoder reports): positions, velocities, applied accelerations.
  const std::vector<double>& true_position() const { return q_; }
  const std::vector<double>& true_velocity() const { return v_; }
  const std::vector<double>& applied_acceleration() const { return a_; }
  /// Steps in which the actuator saturated (velocity or acceleration) on any joint, and steps in
  /// which a joint hit a position stop.
  std::uint64_t saturated_steps() const { return saturated_steps_; }
  std::uint64_t position_stop_steps() const { return stop_steps_; }
  /// Writes one CSV row per integration step (t_s, then per joint ref, q, v, a) to log, or
  /// nothing when null. The header row is written now.
  void set_log(std::ostream* log);

 protected:
  Result on_configure() override;
  Result on_deactivate() override;
  Result on_read(double time_s, double period_s) override;
  Result on_write(double time_s, double period_s) override;

 private:
  struct Command {
    double apply_s = 0.0;
    std::vector<double> position;
    std::vector<double> velocity;
  };
  void step();
  void hold_here();
  double measure(std::size_t joint);

  SimulatedArmConfig config_;
  std::vector<double> initial_position_;
  std::vector<double> q_, v_, a_, integral_;
  std::vector<double> ref_q_, ref_v_;
  std::deque<Command> pending_;
  std::uint64_t steps_ = 0;
  std::uint64_t saturated_steps_ = 0;
  std::uint64_t stop_steps_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::ostream* log_ = nullptr;
};

}  // namespace dockplan::hardware
