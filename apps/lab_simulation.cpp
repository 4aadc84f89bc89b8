#include "lab_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

#include <time.h>

#include <nlohmann/json.hpp>

#include "dockplan/hardware/acoustic_sensor.hpp"
#include "dockplan/hardware/auv_state_conversion.hpp"
#include "dockplan/hardware/axis_bridge.hpp"
#include "dockplan/hardware/simulated_arm.hpp"
#include "dockplan/hardware/simulated_gantry.hpp"
#include "dockplan/msg/AuvStatePubSubTypes.h"
#include "dockplan/msg/CommandRequest.h"
#include "dockplan/msg/GantrySetpointPubSubTypes.h"
#include "dockplan/msg/GantryStatePubSubTypes.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/topic.hpp"
#include "model_flags.hpp"
#include "model_paths.hpp"

namespace dockplan::apps {
namespace {

namespace docking = planner::docking;
using Clock = std::chrono::steady_clock;

// Simulated time moves on once the sample a step sent has arrived; a best-effort sample lost on
// loopback (rare) must not stall the run, so each wait is bounded.
constexpr auto kDeliveryTimeout = std::chrono::milliseconds(200);

// CPU time of the process so far (all threads), s.
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool await(const std::function<std::uint64_t()>& count, std::uint64_t target) {
  const auto deadline = Clock::now() + kDeliveryTimeout;
  while (count() < target) {
    if (Clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

// A reader that keeps the newest sample and counts them.
template <class PubSub>
class Latest {
 public:
  using Sample = typename PubSub::type;
  Latest(transport::Participant& p, std::string_view topic, const transport::TopicQos& qos)
      : reader_(p, topic, qos, [this](Sample& s, const eprosima::fastdds::dds::SampleInfo&) {
          std::lock_guard lock(mutex_);
          sample_ = s;
          ++count_;
        }) {}
  std::uint64_t count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  Sample get() const {
    std::lock_guard lock(mutex_);
    return sample_;
  }
  /// f(newest sample) under the lock: a part of it without copying the rest.
  template <class F>
  auto with(F f) const {
    std::lock_guard lock(mutex_);
    return f(sample_);
  }
  const transport::MatchedPeers& matched() const { return reader_.matched(); }

 private:
  mutable std::mutex mutex_;
  Sample sample_;
  std::uint64_t count_ = 0;
  transport::Reader<PubSub> reader_;
};

void wait_matched(const transport::MatchedPeers& peers, std::size_t count, const char* what) {
  if (!peers.wait_for_count(count, Clock::now() + std::chrono::seconds(15))) {
    throw std::runtime_error(std::string("loopback DDS: ") + what + " never matched");
  }
}

planner::Analysis load_analysis(const solver::KinematicChain& chain, const solver::ClearanceModel* clearance,
                                const planner::Study& study, const std::filesystem::path& model) {
  planner::Analysis analysis = planner::analyze(chain, clearance, study, {});
  analysis.model_sha256 = planner::file_sha256(model);
  return analysis;
}

}  // namespace

SimSummary RunLabSimulation(const hardware::Scenario& scenario_in, const std::filesystem::path& default_model_file,
                            const std::filesystem::path& default_study_file, const SimOptions& options) {
  const auto wall0 = Clock::now();
  hardware::Scenario scenario = scenario_in;
  if (!std::isnan(options.lateral_velocity_mps)) scenario.path.lateral_velocity_mps = options.lateral_velocity_mps;
  if (!std::isnan(options.drift_start_s)) scenario.path.drift_start_s = options.drift_start_s;
  if (!std::isnan(options.drift_centre_s)) {
    const double u = std::isnan(options.crossing_u_m) ? 0.0 : options.crossing_u_m;
    const double drifting_s = std::max(0.0, options.drift_centre_s - scenario.path.drift_start_s);
    scenario.path.start_offset_m.x() = u - scenario.path.lateral_velocity_mps * drifting_s;
  }
  if (!std::isnan(options.crossing_v_m)) scenario.path.start_offset_m.y() = options.crossing_v_m;
  const std::filesystem::path model = scenario.model.empty() ? default_model_file : scenario.model;
  const std::filesystem::path study_file = scenario.study.empty() ? default_study_file : scenario.study;
  if (!(options.control_rate_hz >= 1.0 && options.control_rate_hz <= 1000.0)) {
    throw std::invalid_argument("--rate = " + std::to_string(options.control_rate_hz) + ": must be in [1, 1000] Hz");
  }
  const double ratio = options.bridge_rate_hz / options.control_rate_hz;
  const int cycles_per_tick = static_cast<int>(std::lround(ratio));
  if (cycles_per_tick < 1 || std::abs(ratio - cycles_per_tick) > 1e-9) {
    throw std::invalid_argument("the bridge rate " + std::to_string(options.bridge_rate_hz) +
                                " Hz must be a whole multiple of the control rate " +
                                std::to_string(options.control_rate_hz) + " Hz");
  }

  planner::Study study = planner::load_study(study_file);
  const ModelFlags flags{model.string(), options.root_link, options.tip_link, options.package_paths};
  const solver::ChainOptions chain_options = flags.chain_options(study.root_link, study.tip_link);
  study.root_link = chain_options.root_link;
  study.tip_link = chain_options.tip_link;
  const auto chain = solver::KinematicChain::FromUrdfFile(model, chain_options);
  std::optional<solver::ClearanceModel> clearance;
  if (study.collision_checking) clearance = flags.clearance(chain, "sim");
  const planner::Analysis analysis =
      options.analysis ? *options.analysis : load_analysis(chain, clearance ? &*clearance : nullptr, study, model);
  const Eigen::Vector3d ref =
      scenario.reference_point_m.value_or(chain.X_R_fixed(study.reference_link).translation());
  scenario.reference_point_m = ref;
  hardware::Validate(scenario);
  const hardware::PathFrame frame = hardware::MakePathFrame(scenario.path.heading_rad, scenario.path.pitch_rad);

  // Devices.
  const std::string arm_file = options.arm_config.empty() ? (models_dir() / "hitl_4dof.pid.yaml").string()
                                                          : options.arm_config;
  hardware::SimulatedArmConfig arm_config = hardware::LoadSimulatedArmConfig(arm_file, options.preset);
  arm_config.seed += options.seed_offset;
  hardware::SimulatedArm arm(hardware::ArmAxes(chain), arm_config, scenario.arm_start_rad);
  auto gantry = hardware::MakeSimulatedGantry(scenario.gantry, hardware::PathTruth(scenario.path, ref, 0.0).position_m);
  hardware::AcousticSensor sensor(scenario.sensor, scenario.seed + options.seed_offset);

  // The planner.
  docking::ControllerOptions controller_options;
  controller_options.rate_hz = options.control_rate_hz;
  // The vehicle-state timeout is the controller's default: derived from the sensor's measured
  // rate and latency, as in a deployment.
  controller_options.prediction =
      options.position_only_prediction ? docking::PredictionModel::kPositionOnly : docking::PredictionModel::kVelocity;
  controller_options.delay_compensation = options.delay_compensation;
  if (!std::isnan(options.prediction_filter_s)) controller_options.prediction_filter_s = options.prediction_filter_s;
  // The navigation source's velocity noise is known from its data sheet (here: the scenario); a
  // deployment configures it likewise. The pose covariance of each fix carries the position noise.
  if (options.estimator_matched_to_sensor && scenario.sensor.mode == hardware::SensorConfig::Mode::kDvlIns) {
    controller_options.estimator.velocity_std_mps = std::max(1e-3, scenario.sensor.velocity_noise_mps);
  }
  // ... and the vehicle's motion from the scenario: the gantry drives the mock-up at a constant
  // velocity plus an optional sinusoidal sway (amplitude A, period T), whose velocity A·2π/T turns
  // over in a quarter period; the white-acceleration density that covers that change is
  // (A·2π/T)² / (T/4), floored at 1e-4 m²/s³ (0.01 m/s of velocity change over 1 s, for what
  // the scenario does not model). A still current would otherwise be tracked as if it could change
  // by 0.1 m/s within a second (the estimator's default), and the prediction to capture, seconds
  // ahead, would carry that uncertainty.
  if (options.estimator_matched_to_sensor) {
    const double a = scenario.path.sway_amplitude_m, period = scenario.path.sway_period_s;
    const double sway_speed = period > 0.0 ? a * 2.0 * std::numbers::pi / period : 0.0;
    const double psd = period > 0.0 ? sway_speed * sway_speed / (0.25 * period) : 0.0;
    controller_options.estimator.acceleration_psd = std::max(1e-4, psd);
  }
  docking::DockingController controller(chain, analysis, clearance ? &*clearance : nullptr, controller_options);

  // One participant per role; with DDS-Security each takes its role's enclave (the gantry and the
  // logger, which reads setpoints, the bridge's; the sensor, which also moves the mock-up with
  // the gantry, the vehicle's).
  const transport::ParticipantOptions& dds = options.dds;
  transport::Participant planner_participant(transport::ForEnclave(dds, "planner"), "sim planner");
  transport::Participant bridge_participant(transport::ForEnclave(dds, "bridge"), "sim arm bridge");
  transport::Participant gantry_participant(transport::ForEnclave(dds, "bridge"), "sim gantry");
  transport::Participant sensor_participant(transport::ForEnclave(dds, "vehicle"), "sim sensor");
  transport::Participant operator_participant(transport::ForEnclave(dds, "operator"), "sim operator");
  transport::Participant logger_participant(transport::ForEnclave(dds, "bridge"), "sim logger");

  transport::DockingNodeOptions node_options;
  node_options.rate_hz = options.control_rate_hz;
  node_options.drive_clock_externally = true;
  transport::DockingNode node(planner_participant, controller, node_options, analysis.model_sha256);
  hardware::BridgeOptions bridge_options;
  bridge_options.gate.extrapolate = !options.zero_order_hold;
  bridge_options.gate.watchdog_s =
      options.watchdog_s > 0.0 ? options.watchdog_s : std::max(0.1, 2.5 / options.control_rate_hz);
  hardware::ArmBridge arm_bridge(bridge_participant, arm, bridge_options);
  hardware::BridgeOptions gantry_options;
  gantry_options.gate.watchdog_s = 0.1;
  hardware::GantryBridge gantry_bridge(gantry_participant, *gantry, gantry_options);
  transport::Writer<msg::GantrySetpointPubSubType> scenario_writer(sensor_participant, transport::topics::kGantrySetpoint,
                                                                   transport::qos::kState);
  Latest<msg::GantryStatePubSubType> sensor_truth(sensor_participant, transport::topics::kGantryState,
                                                  transport::qos::kState);
  transport::Writer<msg::AuvStatePubSubType> sensor_writer(sensor_participant, transport::topics::kAuvState,
                                                           transport::qos::kStream);
  Latest<msg::JointSetpointPubSubType> logged_setpoints(logger_participant, transport::topics::kJointSetpoint,
                                                        transport::qos::kStreamReader);
  transport::CommandClient client(operator_participant);

  wait_matched(scenario_writer.matched(), 1, "gantry setpoint → gantry bridge");
  wait_matched(sensor_truth.matched(), 1, "gantry state → sensor");
  wait_matched(sensor_writer.matched(), 1, "auv_state → planner");
  wait_matched(node.setpoint_readers(), 2, "joint_setpoint → bridge and logger");
  wait_matched(node.joint_state_writers(), 1, "joint_states → planner");
  if (!client.wait_for_service(std::chrono::seconds(15))) throw std::runtime_error("the command service never matched");

  if (auto r = arm_bridge.start(0.0); !r.ok()) throw std::runtime_error("arm: " + r.message);
  if (auto r = gantry_bridge.start(0.0); !r.ok()) throw std::runtime_error("gantry: " + r.message);

  SimSummary out;
  out.scenario = scenario.name;
  out.lateral_velocity_mps = scenario.path.lateral_velocity_mps;
  for (const auto& j : chain.joints()) out.joint_names.push_back(j.name);
  const double dt = 1.0 / options.bridge_rate_hz;
  bool started = false;
  double start_s = 0.0;
  double latest_fix[3] = {std::nan(""), std::nan(""), std::nan("")};
  double tracking_sum = 0.0, path_sum = 0.0;
  double servoing_since_s = -1.0;
  std::uint64_t tracked = 0;
  msg::GantrySetpoint gantry_sp;
  gantry_sp.axes({"x", "y", "z"});
  msg::AuvState auv;
  out.control_rate_hz = options.control_rate_hz;
  out.bridge_rate_hz = options.bridge_rate_hz;
  out.log.reserve(static_cast<std::size_t>(scenario.duration_s / dt) + 2);
  std::vector<double> p(3), v(3);
  Eigen::VectorXd q(chain.dof());
  const auto wall_start = Clock::now();
  const double cpu_start = process_cpu_s();
  for (std::uint64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (options.realtime) std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(t));
    // 1. The scenario commands the gantry along the path (clamped to its axes).
    const hardware::VehicleTruth path = hardware::PathTruth(scenario.path, ref, t);
    for (int i = 0; i < 3; ++i) {
      const auto a = static_cast<std::size_t>(i);
      p[a] = std::clamp(path.position_m[i], scenario.gantry.lower_m[a], scenario.gantry.upper_m[a]);
      v[a] = std::clamp(path.velocity_mps[i], -scenario.gantry.max_velocity_mps, scenario.gantry.max_velocity_mps);
    }
    gantry_sp.seq(k);
    gantry_sp.position(p);
    gantry_sp.velocity(v);
    const auto gantry_received = gantry_bridge.counters().received;
    scenario_writer.write(gantry_sp);
    await([&] { return gantry_bridge.counters().received; }, gantry_received + 1);
    // 2. The gantry moves and reports where the mock-up is.
    const auto truth_count = sensor_truth.count();
    gantry_bridge.cycle(t, k == 0 ? 0.0 : dt);
    await([&] { return sensor_truth.count(); }, truth_count + 1);
    const msg::GantryState gs = sensor_truth.get();
    hardware::VehicleTruth truth;
    truth.time_s = t;
    truth.orientation = frame.body;
    if (gs.position().size() == 3) {
      truth.position_m = {gs.position()[0], gs.position()[1], gs.position()[2]};
      truth.velocity_mps = {gs.velocity()[0], gs.velocity()[1], gs.velocity()[2]};
    }
    // 3. The sensor pings and its fixes go to the planner.
    for (const auto& fix : sensor.update(truth)) {
      hardware::ToAuvState(fix, 0.0, &auv);
      const auto states = node.counters().vehicle_states;
      sensor_writer.write(auv);
      await([&] { return node.counters().vehicle_states; }, states + 1);
      for (int i = 0; i < 3; ++i) latest_fix[i] = fix.position_m[i];
      ++out.fixes;
    }
    // 4. The arm's bridge: device read (the arm integrates to t at 1 kHz), setpoint, state.
    const auto joint_states = node.counters().joint_states;
    arm_bridge.cycle(t, k == 0 ? 0.0 : dt);
    await([&] { return node.counters().joint_states; }, joint_states + 1);
    // 5. The planner ticks at its own rate.
    if (k % static_cast<std::uint64_t>(cycles_per_tick) == 0) {
      const auto written = node.counters().setpoints;
      const auto received = arm_bridge.counters().received;
      node.step(t);
      if (node.counters().setpoints > written) {
        await([&] { return arm_bridge.counters().received; }, received + 1);
      }
    }
    // 6. The operator starts the docking; simulated time waits for the preparation solve.
    if (!started && t >= options.start_after_s) {
      const auto result = client.send(msg::CommandRequest_Constants::START, scenario.path.heading_rad,
                                      scenario.path.pitch_rad, std::chrono::seconds(10));
      if (result.call != transport::CallStatus::kOk || !result.accepted) {
        throw std::runtime_error("START refused: " + (result.call != transport::CallStatus::kOk
                                                          ? std::string(transport::to_string(result.call))
                                                          : result.message));
      }
      started = true;
      start_s = t;
      while (controller.preparation_solving()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // 7. Log, and stop at DOCKED, FALLBACK or the time limit.
    const docking::StatusSnapshot status = controller.status();
    SimLogRow row;
    row.t_s = t;
    row.phase = static_cast<int>(status.phase);
    for (int i = 0; i < 3; ++i) {
      row.truth[i] = truth.position_m[i];
      row.fix[i] = latest_fix[i];
    }
    row.tracking_error_m = status.tracking_error_m;
    for (int i = 0; i < chain.dof(); ++i) q[i] = arm.true_position()[static_cast<std::size_t>(i)];
    // The true docking point: where the vehicle's grasp point will be when it reaches the TCP's
    // along-path position (the scenario's path, known here and hidden from the planner).
    const Eigen::Vector3d tcp = chain.X_RT(q).translation();
    const double ahead_s = (tcp - path.position_m).dot(frame.d) / scenario.path.approach_speed_mps;
    const Eigen::Vector3d r = tcp - hardware::PathTruth(scenario.path, ref, t + ahead_s).position_m;
    row.path_error_m = (r - r.dot(frame.d) * frame.d).norm();
    for (int i = 0; i < 3; ++i) row.tcp[i] = tcp[i];
    row.setpoint = logged_setpoints.with([](const msg::JointSetpoint& sp) { return sp.position(); });
    row.joints = arm.position();
    if (status.phase == docking::Phase::kServoing && servoing_since_s < 0.0) servoing_since_s = t;
    // The errors count once the arm has converged from the nominal pose onto the predicted path:
    // after the controller's own grace period, as its tracking-error bound does.
    const bool converged = servoing_since_s >= 0.0 && t - servoing_since_s >= controller_options.tracking_error_grace_s;
    if ((status.phase == docking::Phase::kServoing || status.phase == docking::Phase::kDocking) && converged) {
      tracking_sum += status.tracking_error_m;
      path_sum += row.path_error_m;
      out.tracking_max_m = std::max(out.tracking_max_m, status.tracking_error_m);
      ++tracked;
    }
    out.log.push_back(std::move(row));
    out.phase = std::string(docking::to_string(status.phase));
    out.reason = status.reason;
    out.simulated_s = t;
    if (status.phase == docking::Phase::kDocked) {
      out.docked = true;
      out.time_to_capture_s = t - start_s;
      break;
    }
    if (status.phase == docking::Phase::kFallback || t >= scenario.duration_s) break;
  }
  if (!out.docked && out.phase != "FALLBACK") out.reason = "time limit " + std::to_string(scenario.duration_s) + " s: " + out.reason;
  out.tracking_mae_m = tracked > 0 ? tracking_sum / static_cast<double>(tracked) : 0.0;
  out.path_error_mae_m = tracked > 0 ? path_sum / static_cast<double>(tracked) : 0.0;
  out.limit_violations = arm_bridge.counters().refused + arm.position_stop_steps();
  out.dropouts = sensor.dropouts();
  out.outliers = sensor.outliers();
  arm_bridge.stop();
  gantry_bridge.stop();
  out.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  out.wall_loop_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  out.cpu_loop_s = process_cpu_s() - cpu_start;
  return out;
}

std::string SummaryJson(const SimSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["docked"] = s.docked;
  j["phase"] = s.phase;
  j["reason"] = s.reason;
  j["tracking_mae_m"] = s.tracking_mae_m;
  j["tracking_max_m"] = s.tracking_max_m;
  j["path_error_mae_m"] = s.path_error_mae_m;
  j["time_to_capture_s"] = s.docked ? nlohmann::json(s.time_to_capture_s) : nlohmann::json(nullptr);
  j["limit_violations"] = s.limit_violations;
  j["lateral_velocity_mps"] = s.lateral_velocity_mps;
  j["simulated_s"] = s.simulated_s;
  j["wall_s"] = s.wall_s;
  j["wall_loop_s"] = s.wall_loop_s;
  j["cpu_loop_s"] = s.cpu_loop_s;
  // The figures a timing target reads: wall and CPU seconds per simulated second of the loop.
  const double simulated = std::max(s.simulated_s, 1e-9);
  j["wall_per_simulated_s"] = s.wall_loop_s / simulated;
  j["cpu_per_simulated_s"] = s.cpu_loop_s / simulated;
  j["simulated_per_wall"] = s.wall_loop_s > 0.0 ? s.simulated_s / s.wall_loop_s : 0.0;
  j["control_rate_hz"] = s.control_rate_hz;
  j["bridge_rate_hz"] = s.bridge_rate_hz;
  j["sensor"] = {{"fixes", s.fixes}, {"dropouts", s.dropouts}, {"outliers", s.outliers}};
  return j.dump(2);
}

namespace {

const char* kPhaseColours[] = {"#dddddd", "#fde68a", "#bfdbfe", "#bbf7d0", "#22c55e", "#fca5a5", "#9ca3af"};
const char* kPhaseNames[] = {"IDLE", "PREPARATION", "SERVOING", "DOCKING", "DOCKED", "FALLBACK", "SHUTDOWN"};

void write_svg(const SimSummary& s, std::ostream& out) {
  const double W = 900, H = 420, left = 70, right = 20, top = 40, bottom = 70;
  const double t_end = std::max(s.simulated_s, 1e-3);
  double e_max = 0.01;
  for (const auto& r : s.log) e_max = std::max({e_max, r.tracking_error_m, r.path_error_m});
  e_max = std::min(e_max, 1.0);
  const auto X = [&](double t) { return left + (W - left - right) * t / t_end; };
  const auto Y = [&](double e) { return top + (H - top - bottom) * (1.0 - std::min(e, e_max) / e_max); };
  char buf[256];
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"20\" font-size=\"14\">dockplan sim %s: tracking error and phase (docked: %s)</text>\n",
                left, s.scenario.c_str(), s.docked ? "yes" : "no");
  out << buf;
  // Phase bands under the plot.
  for (std::size_t i = 0; i < s.log.size();) {
    std::size_t j = i;
    while (j < s.log.size() && s.log[j].phase == s.log[i].phase) ++j;
    const double t1 = j < s.log.size() ? s.log[j].t_s : t_end;
    std::snprintf(buf, sizeof buf, "<rect x=\"%.2f\" y=\"%g\" width=\"%.2f\" height=\"14\" fill=\"%s\"/>\n", X(s.log[i].t_s),
                  H - bottom + 22, std::max(0.5, X(t1) - X(s.log[i].t_s)), kPhaseColours[std::clamp(s.log[i].phase, 0, 6)]);
    out << buf;
    i = j;
  }
  for (int p = 0; p < 7; ++p) {
    std::snprintf(buf, sizeof buf, "<rect x=\"%g\" y=\"%g\" width=\"10\" height=\"10\" fill=\"%s\"/><text x=\"%g\" y=\"%g\">%s</text>\n",
                  left + 110.0 * p, H - 18.0, kPhaseColours[p], left + 110.0 * p + 14, H - 9.0, kPhaseNames[p]);
    out << buf;
  }
  // Axes and grid.
  std::snprintf(buf, sizeof buf, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#444\"/>\n", left, top,
                W - left - right, H - top - bottom);
  out << buf;
  for (int g = 0; g <= 4; ++g) {
    const double e = e_max * g / 4.0;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">%.0f mm</text>\n", left - 6, Y(e) + 4, 1000.0 * e);
    out << buf;
  }
  for (int g = 0; g <= 5; ++g) {
    const double t = t_end * g / 5.0;
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%.1f s</text>\n", X(t), H - bottom + 15, t);
    out << buf;
  }
  const auto polyline = [&](const char* colour, const std::function<double(const SimLogRow&)>& value) {
    out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
    for (const auto& r : s.log) {
      if (r.phase != 2 && r.phase != 3) continue;  // errors mean something while servoing
      std::snprintf(buf, sizeof buf, "%.2f,%.2f ", X(r.t_s), Y(value(r)));
      out << buf;
    }
    out << "\"/>\n";
  };
  polyline("#1d4ed8", [](const SimLogRow& r) { return r.tracking_error_m; });
  polyline("#dc2626", [](const SimLogRow& r) { return r.path_error_m; });
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"%g\" fill=\"#1d4ed8\">tracking error (TCP to predicted grasp point), MAE %.1f mm</text>\n"
                "<text x=\"%g\" y=\"%g\" fill=\"#dc2626\">true error (TCP to the true docking point), MAE %.1f mm</text>\n",
                left + 10, top + 16, 1000.0 * s.tracking_mae_m, left + 10, top + 32, 1000.0 * s.path_error_mae_m);
  out << buf << "</svg>\n";
}

}  // namespace

void WriteSimOutputs(const SimSummary& s, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "log.csv");
    csv << "t_s,phase,truth_x_m,truth_y_m,truth_z_m,fix_x_m,fix_y_m,fix_z_m,tcp_x_m,tcp_y_m,tcp_z_m,tracking_error_m,"
           "true_error_m";
    for (const auto& n : s.joint_names) csv << ",setpoint_" << n << "_rad";
    for (const auto& n : s.joint_names) csv << ",joint_" << n << "_rad";
    csv << '\n';
    char buf[64];
    for (const auto& r : s.log) {
      std::snprintf(buf, sizeof buf, "%.3f,%s", r.t_s, kPhaseNames[std::clamp(r.phase, 0, 6)]);
      csv << buf;
      for (double x : {r.truth[0], r.truth[1], r.truth[2], r.fix[0], r.fix[1], r.fix[2], r.tcp[0], r.tcp[1], r.tcp[2],
                       r.tracking_error_m, r.path_error_m}) {
        std::snprintf(buf, sizeof buf, ",%.6f", x);
        csv << buf;
      }
      for (std::size_t i = 0; i < s.joint_names.size(); ++i) {
        std::snprintf(buf, sizeof buf, ",%.6f", i < r.setpoint.size() ? r.setpoint[i] : std::nan(""));
        csv << buf;
      }
      for (std::size_t i = 0; i < s.joint_names.size(); ++i) {
        std::snprintf(buf, sizeof buf, ",%.6f", i < r.joints.size() ? r.joints[i] : std::nan(""));
        csv << buf;
      }
      csv << '\n';
    }
  }
  std::ofstream(dir / "summary.json") << SummaryJson(s) << '\n';
  std::ofstream svg(dir / "tracking.svg");
  write_svg(s, svg);
}

}  // namespace dockplan::apps
