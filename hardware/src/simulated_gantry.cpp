#include "dockplan/hardware/simulated_gantry.hpp"

namespace dockplan::hardware {

std::vector<AxisSpec> GantryAxes(const GantryConfig& g) {
  std::vector<AxisSpec> axes;
  const char* names[] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    axes.push_back({names[i], g.lower_m[i], g.upper_m[i], g.max_velocity_mps, g.max_acceleration_mps2});
  }
  return axes;
}

SimulatedArmConfig GantryServoConfig() {
  SimulatedArmConfig c;
  c.preset = "gantry";
  c.gains = {.kp_per_s2 = 400.0, .ki_per_s3 = 0.0, .kd_per_s = 40.0, .integral_limit_rad_s = 0.0,
             .velocity_feedforward = true};
  c.actuator_limit_scale = 1.0;
  return c;
}

std::unique_ptr<SimulatedArm> MakeSimulatedGantry(const GantryConfig& gantry, const Eigen::Vector3d& start_m) {
  return std::make_unique<SimulatedArm>(GantryAxes(gantry), GantryServoConfig(),
                                        std::vector<double>{start_m.x(), start_m.y(), start_m.z()});
}

}  // namespace dockplan::hardware
