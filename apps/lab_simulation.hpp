#pragma once
// The simulated lab docking run behind `dockplan sim` and `dockplan sim-sweep`: in one process,
// one loopback DDS participant per role — the planner (DockingController + DockingNode), the arm's
// bridge with the simulated arm, the gantry's bridge with its scenario, the acoustic sensor, the
// operator who sends START, and a logger — stepped on one simulated clock.

#include <cstdint>
#include <limits>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dockplan/hardware/scenario.hpp"
#include "dockplan/planner/analysis.hpp"
#include "dockplan/transport/participant.hpp"

namespace dockplan::apps {

/// How to run a scenario; defaults in brackets.
struct SimOptions {
  /// The chain's root and tip links ["": the study's root_link / tip_link, else the URDF's] and
  /// the mesh folders (see ModelFlags).
  std::string root_link;
  std::string tip_link;
  std::vector<std::string> package_paths;
  /// Simulated-arm file (PID presets, actuator) ["": models/hitl_4dof.pid.yaml].
  std::string arm_config;
  std::string preset;               ///< PID preset ["": the file's]
  double control_rate_hz = 100.0;   ///< the controller's tick rate, Hz [100]
  double bridge_rate_hz = 100.0;    ///< bridge cycles (device read/write, states published), Hz [100]
  bool zero_order_hold = false;     ///< the bridge holds positions between setpoints [false]
  double watchdog_s = 0.0;          ///< the bridge's watchdog, s [0: 0.1, or 2.5 control periods if longer]
  /// Keep wall time (HITL); off: as fast as DDS delivery allows [false].
  bool realtime = false;
  double start_after_s = 0.2;       ///< START is sent at this simulated time, s [0.2]
  std::uint64_t seed_offset = 0;    ///< added to the scenario's and the arm's seeds (repetitions) [0]
  /// Scenario overrides (sweeps): lateral velocity, m/s; NaN keeps the scenario's.
  double lateral_velocity_mps = std::numeric_limits<double>::quiet_NaN();
  /// ... and the time at which the drift crosses the path's start offset v0 line (u = 0), s: the
  /// start offset u0 becomes −lateral_velocity·drift_centre_s, so every lateral speed of a sweep
  /// passes the region's centre at the same time; NaN keeps the scenario's u0.
  double drift_centre_s = std::numeric_limits<double>::quiet_NaN();
  /// The path (u, v), m, the drift crosses at drift_centre_s (u0 = u − lateral·drift_centre_s,
  /// v0 = v); NaN: (0, scenario's v0).
  double crossing_u_m = std::numeric_limits<double>::quiet_NaN();
  double crossing_v_m = std::numeric_limits<double>::quiet_NaN();
  /// The drift starts at this time, s (VehiclePath::drift_start_s); with drift_centre_s the start
  /// offset is then u − lateral·(drift_centre_s − drift_start_s); NaN keeps the scenario's.
  double drift_start_s = std::numeric_limits<double>::quiet_NaN();
  /// The controller's prediction: false = velocity-based (its default), true = position-only
  /// (the paper's servoing) [false].
  bool position_only_prediction = false;
  /// The controller compensates its delays (extrapolates the estimate to now, adds the measured
  /// latency to the horizon) [true].
  bool delay_compensation = true;
  /// The controller's low-pass on the predicted path, s; NaN: the controller's default.
  double prediction_filter_s = std::numeric_limits<double>::quiet_NaN();
  /// The estimator is configured for the scenario: its measured-velocity noise is the sensor's
  /// (velocity_noise_mps) and its process noise covers the vehicle's motion (see the .cpp) [true];
  /// false: the estimator's defaults (0.05 m/s, 0.01 m²/s³).
  bool estimator_matched_to_sensor = true;
  /// The study's analysis (model hash set), when the caller has it: runs of one scenario share it
  /// (Monte Carlo); null: analysed at the start of the run [null].
  std::shared_ptr<const planner::Analysis> analysis;
  transport::ParticipantOptions dds;
};

/// One row of the run's log (every bridge cycle).
struct SimLogRow {
  double t_s = 0.0;
  int phase = 0;
  double truth[3] = {0, 0, 0};      ///< mock-up grasp point (the gantry's true position), m
  double fix[3] = {0, 0, 0};        ///< the latest sensor fix delivered, m
  double tcp[3] = {0, 0, 0};        ///< the arm's true TCP position, m
  double tracking_error_m = 0.0;    ///< the controller's: TCP to predicted grasp point, m
  double path_error_m = 0.0;        ///< truth: TCP to the true docking point (across the path), m
  std::vector<double> setpoint;     ///< the latest joint setpoint, rad
  std::vector<double> joints;       ///< the arm's measured joint positions, rad
};

/// What a run came to (summary.json).
struct SimSummary {
  std::string scenario;
  bool docked = false;
  std::string phase;
  std::string reason;
  /// Mean of the controller's tracking error while servoing and docking, from the end of the
  /// controller's tracking_error_grace_s (2 s) after SERVOING began (the convergence from the
  /// nominal pose is not tracking), m; tracking_max_m likewise.
  double tracking_mae_m = 0.0;
  double tracking_max_m = 0.0;
  double path_error_mae_m = 0.0;  ///< mean true error (TCP to the true docking point) while servoing, m
  double time_to_capture_s = -1.0;  ///< START → DOCKED, simulated s; -1 when not docked
  std::uint64_t limit_violations = 0;  ///< setpoints the bridge refused + arm position-stop steps
  double lateral_velocity_mps = 0.0;
  double simulated_s = 0.0;
  double wall_s = 0.0;       ///< the whole run: analysis, discovery, simulation, s
  double wall_loop_s = 0.0;  ///< the simulation loop alone (START's preparation solve included), s
  /// CPU time of the whole process (every thread: DDS, the re-plan worker) during the loop, s:
  /// less sensitive to a shared machine's load than wall_loop_s.
  double cpu_loop_s = 0.0;
  double control_rate_hz = 0.0;  ///< the controller's tick rate, Hz
  double bridge_rate_hz = 0.0;   ///< the bridges' cycle rate, Hz
  std::uint64_t fixes = 0, dropouts = 0, outliers = 0;
  std::vector<std::string> joint_names;
  std::vector<SimLogRow> log;
};

/// Runs the scenario. model/study: used when the scenario names none. Throws with a message
/// naming the file or option on bad input.
SimSummary RunLabSimulation(const hardware::Scenario& scenario, const std::filesystem::path& model,
                            const std::filesystem::path& study, const SimOptions& options);

/// Writes log.csv, summary.json and tracking.svg into dir.
void WriteSimOutputs(const SimSummary& summary, const std::filesystem::path& dir);
/// summary.json's content.
std::string SummaryJson(const SimSummary& summary);

}  // namespace dockplan::apps
