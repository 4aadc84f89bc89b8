#pragma once
// What the docking tests share: the reference arm, a real acceleration-aware analysis of one
// direction on a 9 × 9 grid (~40 ms, computed once), and a simulated vehicle on a straight path.

#include <cmath>
#include <numbers>
#include <string>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::testing {

inline const solver::KinematicChain& servo_chain() {
  static const solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(
      std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf");
  return chain;
}

/// Heading 180°, pitch 0, offsets ±0.4 m in 0.1 m steps, d_th 0.15 m, v_th 0.05 m/s,
/// acceleration-aware: Q is the inner 7 × 7 paths (less one), m(P) 0.11–0.148 m/s there.
inline const planner::Analysis& servo_analysis() {
  static const planner::Analysis analysis = [] {
    const planner::Study study = planner::parse_study(R"(
name: servo
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 0.4, step_m: 0.1}
d_th_m: 0.15
v_th_mps: 0.05
acceleration_aware: true
)",
                                                      "servo.yaml");
    planner::AnalysisOptions options;
    options.threads = 1;
    return planner::analyze(servo_chain(), nullptr, study, options);
  }();
  return analysis;
}

inline solver::ApproachDirection servo_direction() {
  return solver::ApproachDirection::FromDegrees(180.0, 0.0);
}

inline Eigen::Vector3d reference_point() {
  return servo_chain().X_R_fixed("base_link").translation();
}

/// The nominal docking pose of the servo analysis (inscribed optimal path).
inline planner::NominalDockingPose servo_nominal() {
  const planner::PlanLookup lookup(servo_analysis(), servo_chain());
  planner::PlanQuery query;
  query.heading_rad = std::numbers::pi;
  query.pitch_rad = 0.0;
  return *lookup.answer(query).nominal;
}

/// A vehicle on the servo direction: at time t its grasp point is at offsets
/// (u0 + u_rate·max(0, t − drift_from), v0) and along-path s0 + speed·t.
struct SimulatedVehicle {
  double u0_m = 0.0, v0_m = 0.0, s0_m = 0.0;
  double approach_speed_mps = 0.3;
  double u_rate_mps = 0.0;
  double drift_from_s = 0.0;

  double u(double t) const { return u0_m + u_rate_mps * std::max(0.0, t - drift_from_s); }
  double u_rate(double t) const { return t >= drift_from_s ? u_rate_mps : 0.0; }
  Eigen::Vector3d position(double t) const {
    const solver::ApproachDirection d = servo_direction();
    return reference_point() + u(t) * d.h() + v0_m * d.w() + (s0_m + approach_speed_mps * t) * d.d();
  }
  Eigen::Vector3d velocity(double t) const {
    const solver::ApproachDirection d = servo_direction();
    return u_rate(t) * d.h() + approach_speed_mps * d.d();
  }
  /// A DVL-INS-like sample at t: position, velocity, 2 cm position covariance.
  planner::docking::VehicleStateSample sample(double t) const {
    planner::docking::VehicleStateSample s;
    s.stamp_s = t;
    s.source = "dvl-ins";
    s.p_DV = position(t);
    s.q_DV = Eigen::Quaterniond(servo_direction().R_DB());
    s.v_DV_mps = velocity(t);
    for (int k = 0; k < 6; ++k) s.covariance[static_cast<std::size_t>(k * 7)] = 0.02 * 0.02;
    s.has_velocity = true;
    return s;
  }
};

}  // namespace dockplan::testing
