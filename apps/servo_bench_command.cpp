// dockplan servo-bench: how fast the docking controller's tick is, and how regular its setpoint
// stream is over loopback DDS. Part 1, the tick alone: the controller servoing on a scripted
// swaying vehicle in simulated time (ideal arm: joint states = setpoints), each tick timed on the
// steady clock. Part 2, per rate (100 Hz and 1 kHz): a DockingNode ticking on its own clock, a
// second participant receiving the setpoints; the error of each received period against 1/rate.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <algorithm>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/stamp.hpp"
#include "dockplan/transport/topic.hpp"
#include "latency_stats.hpp"
#include "model_flags.hpp"
#include "scripted_vehicle.hpp"

namespace dockplan::apps {
namespace {

namespace docking = planner::docking;

struct ServoBenchArgs {
  ModelFlags model;
  std::string study = default_study("quick");
  double heading_deg = 180.0;
  double pitch_deg = 0.0;
  int ticks = 100000;
  double rate_hz = 100.0;
  double dds_seconds = 5.0;
  int realtime_priority = 0;
  bool skip_dds = false;
  bool json = false;
  DdsFlags dds;
};

struct Setup {
  solver::KinematicChain chain;
  planner::Analysis analysis;
};

// The script of a vehicle that stays in SERVOING for a long time: far upstream, slow, swaying
// across the optimal path by a fraction of its guaranteed offset.
ScriptedVehicle bench_vehicle(const docking::DockingController& controller, const solver::KinematicChain& chain,
                              const solver::ApproachDirection& direction, double duration_s) {
  const planner::PlanLookup lookup(controller.analysis(), chain);
  planner::PlanQuery query;
  query.heading_rad = direction.heading();
  query.pitch_rad = direction.pitch();
  const planner::PlanAnswer answer = lookup.answer(query);
  if (answer.status != planner::PlanStatus::kOk || !answer.inscribed || !answer.nominal) {
    throw std::runtime_error("no guaranteed region for that direction: " + answer.message);
  }
  ScriptedVehicle v{direction, chain.X_R_fixed(controller.analysis().study.reference_link).translation(),
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 20.0};
  v.u0_m = answer.inscribed->u_m;
  v.v0_m = answer.inscribed->v_m;
  v.speed_mps = 0.05;
  v.s0_m = answer.nominal->s_m - v.speed_mps * (duration_s + 60.0);
  v.sway_amplitude_m = 0.3 * answer.inscribed->guaranteed_offset_m;
  v.sway_period_s = 20.0;
  return v;
}

std::vector<double> time_ticks(const ServoBenchArgs& args, const Setup& setup, const solver::ApproachDirection& direction,
                               std::string* phase_note) {
  docking::ControllerOptions options;
  options.rate_hz = args.rate_hz;
  docking::DockingController controller(setup.chain, setup.analysis, nullptr, options);
  const double dt = 1.0 / args.rate_hz;
  const ScriptedVehicle vehicle = bench_vehicle(controller, setup.chain, direction, args.ticks * dt);
  docking::Setpoint setpoint;
  docking::JointStateSample joints;
  joints.q = solver::JointVector::Zero(setup.chain.dof());
  joints.stamp_s = 0.0;
  controller.offer_joint_state(joints, 0.0);
  controller.offer_vehicle_state(vehicle.at(0.0, 0.0, "bench"), 0.0);
  const auto started = controller.start(direction, 0.0);
  if (!started.accepted) throw std::runtime_error("START refused: " + started.message);

  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(args.ticks));
  double t = 0.0, next_state = 0.1;
  const double limit_s = args.ticks * dt + 120.0;
  while (static_cast<int>(us.size()) < args.ticks && t < limit_s) {
    t += dt;
    if (t >= next_state) {  // 10 Hz navigation, 20 ms old when it arrives
      controller.offer_vehicle_state(vehicle.at(t - 0.02, t - 0.02, "bench"), t);
      next_state += 0.1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const docking::TickResult result = controller.tick(t, &setpoint);
    const auto t1 = std::chrono::steady_clock::now();
    if (result.wrote_setpoint) {
      joints.stamp_s = t;
      joints.q = setpoint.q;
      joints.qd = setpoint.qd;
      controller.offer_joint_state(joints, t);
    }
    if (result.phase == docking::Phase::kServoing) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    } else if (result.phase != docking::Phase::kPreparation) {
      *phase_note = "left SERVOING after " + std::to_string(us.size()) + " ticks: " +
                    std::string(docking::to_string(result.phase)) + " (" + controller.status().reason + ")";
      break;
    }
  }
  return us;
}

// The setpoint stream of a DockingNode at rate_hz, received by a second participant: the
// absolute error of each received period against 1/rate_hz, µs.
std::vector<double> period_errors(const ServoBenchArgs& args, const Setup& setup,
                                  const solver::ApproachDirection& direction, double rate_hz,
                                  std::string* note) {
  docking::ControllerOptions options;
  options.rate_hz = rate_hz;
  docking::DockingController controller(setup.chain, setup.analysis, nullptr, options);
  const ScriptedVehicle vehicle = bench_vehicle(controller, setup.chain, direction, args.dds_seconds + 60.0);

  transport::ParticipantOptions dds = args.dds.options();
  transport::Participant planner_participant(transport::ForEnclave(dds, "planner"), "servo-bench planner");
  transport::Participant bridge_participant(transport::ForEnclave(dds, "bridge"), "servo-bench bridge");
  std::mutex mutex;
  std::vector<double> arrivals;
  arrivals.reserve(static_cast<std::size_t>(rate_hz * (args.dds_seconds + 60.0)));
  std::atomic<bool> recording{false};
  std::mutex q_mutex;
  solver::JointVector q_arm = solver::JointVector::Zero(setup.chain.dof());
  // The ideal arm closes the loop: the newest setpoint received is the arm's position, reported
  // at 200 Hz by a thread of its own (as a bridge would), so joint states keep coming however
  // the setpoint stream is delayed.
  transport::Reader<msg::JointSetpointPubSubType> setpoints(
      bridge_participant, transport::topics::kJointSetpoint, transport::qos::kStream,
      [&](msg::JointSetpoint& sp, const eprosima::fastdds::dds::SampleInfo&) {
        const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
        {
          std::lock_guard lock(q_mutex);
          q_arm = solver::JointVector::Map(sp.position().data(), static_cast<Eigen::Index>(sp.position().size()));
        }
        if (recording.load()) {
          std::lock_guard lock(mutex);
          arrivals.push_back(now);
        }
      });
  const double t0 = transport::WallClockSeconds();
  std::atomic<bool> stop{false};
  std::thread navigation([&] {
    double next_vehicle = 0.0;
    while (!stop.load()) {
      const double now = transport::WallClockSeconds();
      docking::JointStateSample joints;
      joints.stamp_s = now;
      {
        std::lock_guard lock(q_mutex);
        joints.q = q_arm;
      }
      controller.offer_joint_state(joints, now);
      if (now >= next_vehicle) {
        controller.offer_vehicle_state(vehicle.at(now - t0, now, "bench"), now);
        next_vehicle = now + 0.1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  transport::DockingNodeOptions node_options;
  node_options.rate_hz = rate_hz;
  node_options.realtime_priority = args.realtime_priority;
  transport::DockingNode node(planner_participant, controller, node_options, setup.analysis.model_sha256);
  setpoints.matched().wait_for_count(1, std::chrono::steady_clock::now() + std::chrono::seconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto started = controller.start(direction, transport::WallClockSeconds());
  if (!started.accepted) {
    stop = true;
    navigation.join();
    throw std::runtime_error("START refused: " + started.message);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (controller.status().phase != docking::Phase::kServoing && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  recording = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(args.dds_seconds));
  recording = false;
  const docking::StatusSnapshot status = controller.status();
  if (status.phase != docking::Phase::kServoing) {
    *note = std::string("phase ") + std::string(docking::to_string(status.phase)) + " (" + status.reason + ")";
  }
  stop = true;
  navigation.join();
  std::vector<double> errors;
  std::lock_guard lock(mutex);
  for (std::size_t k = 1; k < arrivals.size(); ++k) {
    errors.push_back(std::abs((arrivals[k] - arrivals[k - 1]) - 1.0 / rate_hz) * 1e6);
  }
  return errors;
}

int run(const ServoBenchArgs& args) {
  if (args.ticks < 100 || args.ticks > 10'000'000) {
    throw std::invalid_argument("--ticks = " + std::to_string(args.ticks) + ": must be in [100, 1e7]");
  }
  if (!(args.rate_hz >= 1.0 && args.rate_hz <= 2000.0)) {
    throw std::invalid_argument("--rate = " + std::to_string(args.rate_hz) + ": must be in [1, 2000] Hz");
  }
  if (!(args.dds_seconds >= 0.5 && args.dds_seconds <= 600.0)) {
    throw std::invalid_argument("--dds-seconds = " + std::to_string(args.dds_seconds) + ": must be in [0.5, 600]");
  }
  const auto direction = solver::ApproachDirection::FromDegrees(args.heading_deg, args.pitch_deg);
  Setup setup{args.model.chain(), {}};
  const planner::Study study = planner::load_study(args.study);
  std::fprintf(stderr, "servo-bench: analysing study '%s' on %s\n", study.name.c_str(), setup.chain.model_name().c_str());
  setup.analysis = planner::analyze(setup.chain, nullptr, study, {});

  std::string tick_note;
  std::vector<double> ticks = time_ticks(args, setup, direction, &tick_note);
  std::sort(ticks.begin(), ticks.end());
  nlohmann::json out = {{"ticks", ticks.size()},
                        {"rate_hz", args.rate_hz},
                        {"tick_p50_us", percentile_of_sorted(ticks, 50)},
                        {"tick_p99_us", percentile_of_sorted(ticks, 99)},
                        {"tick_max_us", ticks.empty() ? 0.0 : ticks.back()},
                        {"model", setup.chain.model_name()},
                        {"study", study.name}};
  if (!tick_note.empty()) out["tick_note"] = tick_note;
  if (!args.skip_dds) {
    for (const double rate : {100.0, 1000.0}) {
      std::fprintf(stderr, "servo-bench: setpoint stream at %g Hz for %g s\n", rate, args.dds_seconds);
      std::string note;
      std::vector<double> errors = period_errors(args, setup, direction, rate, &note);
      std::sort(errors.begin(), errors.end());
      const std::string suffix = rate == 100.0 ? "100hz" : "1000hz";
      out["period_p50_error_us_" + suffix] = percentile_of_sorted(errors, 50);
      out["period_p99_error_us_" + suffix] = percentile_of_sorted(errors, 99);
      out["period_max_error_us_" + suffix] = errors.empty() ? 0.0 : errors.back();
      out["periods_" + suffix] = errors.size();
      if (!note.empty()) out["note_" + suffix] = note;
    }
  }
  if (args.json) {
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("tick alone (%zu ticks in SERVOING at %g Hz): p50 %.2f us, p99 %.2f us, max %.2f us\n",
              ticks.size(), args.rate_hz, out["tick_p50_us"].get<double>(), out["tick_p99_us"].get<double>(),
              out["tick_max_us"].get<double>());
  if (!tick_note.empty()) std::printf("  note: %s\n", tick_note.c_str());
  if (!args.skip_dds) {
    for (const char* suffix : {"100hz", "1000hz"}) {
      std::printf("setpoint period error at %s over DDS (%s): p50 %.1f us, p99 %.1f us, max %.1f us (%zu periods)\n",
                  suffix, args.dds.describe().c_str(), out[std::string("period_p50_error_us_") + suffix].get<double>(),
                  out[std::string("period_p99_error_us_") + suffix].get<double>(),
                  out[std::string("period_max_error_us_") + suffix].get<double>(),
                  out[std::string("periods_") + suffix].get<std::size_t>());
    }
  }
  return 0;
}

}  // namespace

Command add_servo_bench_command(CLI::App& app) {
  auto args = std::make_shared<ServoBenchArgs>();
  CLI::App* sub = app.add_subcommand("servo-bench", "Time the docking controller's tick and its setpoint stream over DDS");
  add_model_flags(sub, &args->model, "URDF of the arm");
  sub->add_option("--study", args->study, "study analysed for the controller")->capture_default_str();
  sub->add_option("--heading", args->heading_deg, "approach direction's heading, deg")->capture_default_str();
  sub->add_option("--pitch", args->pitch_deg, "approach direction's pitch, deg")->capture_default_str();
  sub->add_option("--ticks", args->ticks, "ticks timed in SERVOING")->capture_default_str();
  sub->add_option("--rate", args->rate_hz, "controller rate of the tick-alone part, Hz")->capture_default_str();
  sub->add_option("--dds-seconds", args->dds_seconds, "length of each setpoint-stream measurement, s")
      ->capture_default_str();
  sub->add_option("--realtime-priority", args->realtime_priority, "SCHED_FIFO priority of the tick thread (0: off)")
      ->capture_default_str();
  sub->add_flag("--skip-dds", args->skip_dds, "time the tick only");
  sub->add_flag("--json", args->json, "JSON: tick_p50_us, tick_p99_us, period_p99_error_us_100hz, ...");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return run(*args); }};
}

}  // namespace dockplan::apps
