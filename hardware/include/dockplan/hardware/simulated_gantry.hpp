#pragma once
// The simulated 3-axis gantry that moves the AUV mock-up: axes x, y, z in the DS frame, each a
// stiff position servo (the simulated arm's loop and actuator model with the gantry's own gains,
// no encoder noise: the gantry's position is the ground truth the sensor measures).

#include <memory>
#include <vector>

#include "dockplan/hardware/axis_device.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "dockplan/hardware/simulated_arm.hpp"

namespace dockplan::hardware {

/// Axes "x", "y", "z" with the gantry's limits.
std::vector<AxisSpec> GantryAxes(const GantryConfig& gantry);

/// The gantry's servo: ωn = 20 rad/s, ζ = 1, velocity feedforward, 1 kHz, no delay or noise; the
/// drive saturates at the axis limits (actuator_limit_scale 1).
SimulatedArmConfig GantryServoConfig();

/// A simulated gantry starting at start_m (DS frame, m; within the limits).
std::unique_ptr<SimulatedArm> MakeSimulatedGantry(const GantryConfig& gantry, const Eigen::Vector3d& start_m);

}  // namespace dockplan::hardware
