#pragma once
// A scripted vehicle for `dockplan vehicle` and `dockplan servo-bench`: travels along one approach
// path at a constant approach speed, drifts across it at a constant lateral speed (the paper's
// "linear current") plus an optional sinusoidal sway, with a fixed attitude. Ground truth only;
// the simulator's acoustic sensor (hardware/) is the one with noise, latency and dropouts.

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dockplan/planner/docking/vehicle_state.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"

namespace dockplan::apps {

struct ScriptedVehicle {
  solver::ApproachDirection direction;
  Eigen::Vector3d p_DR;            ///< DS reference point, m
  double u0_m = 0.0, v0_m = 0.0;   ///< start path offsets, m
  double s0_m = -3.0;              ///< along-path start, m
  double speed_mps = 0.2;          ///< approach speed along d, m/s
  double lateral_speed_mps = 0.0;  ///< drift along h, m/s
  double sway_amplitude_m = 0.0;   ///< sinusoidal sway along h, m
  double sway_period_s = 20.0;

  /// The state at t seconds after the start, stamped stamp_s.
  planner::docking::VehicleStateSample at(double t, double stamp_s, const std::string& source) const {
    const double omega = 2.0 * std::numbers::pi / sway_period_s;
    const double u = u0_m + lateral_speed_mps * t + sway_amplitude_m * std::sin(omega * t);
    const double u_dot = lateral_speed_mps + sway_amplitude_m * omega * std::cos(omega * t);
    planner::docking::VehicleStateSample sample;
    sample.stamp_s = stamp_s;
    sample.source = source;
    sample.p_DV = p_DR + u * direction.h() + v0_m * direction.w() + (s0_m + speed_mps * t) * direction.d();
    sample.q_DV = Eigen::Quaterniond(direction.R_DB(0.0));
    sample.v_DV_mps = speed_mps * direction.d() + u_dot * direction.h();
    sample.has_velocity = true;
    sample.covariance.fill(0.0);
    for (int k = 0; k < 3; ++k) sample.covariance[static_cast<std::size_t>(7 * k)] = 1e-6;
    for (int k = 3; k < 6; ++k) sample.covariance[static_cast<std::size_t>(7 * k)] = 1e-6;
    return sample;
  }
};

}  // namespace dockplan::apps
