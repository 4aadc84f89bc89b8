// dockplan bridge: the hardware bridge as a process. Reads rt/dockplan/joint_setpoint, validates
// each setpoint (refused ones are counted and reported, never sent), writes the device, and
// publishes rt/dockplan/joint_states; with --gantry the same for the gantry's topics. A watchdog
// holds the device, decelerating, when setpoints stop for --watchdog. Runs until SIGINT/SIGTERM.

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/hardware/axis_bridge.hpp"
#include "dockplan/hardware/loopback_device.hpp"
#include "dockplan/hardware/simulated_arm.hpp"
#include "dockplan/hardware/simulated_gantry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/participant.hpp"
#include "model_flags.hpp"
#include "stop_signals.hpp"

namespace dockplan::apps {
namespace {

struct BridgeArgs {
  std::string device = "sim";
  std::string config;
  std::string preset;
  ModelFlags model = ModelFlags::defaulting_to((models_dir() / "hitl_4dof.urdf").string());
  double rate_hz = 100.0;
  double watchdog_s = 0.1;
  bool gantry = false;
  bool zero_order_hold = false;
  std::vector<double> initial_position;  // deg (m for prismatic joints), URDF order; empty: 0 clamped
  DdsFlags dds;
};

// --initial-position in SI (rad, m), checked against the joint count; the devices check limits.
std::vector<double> initial_position(const BridgeArgs& args, const solver::KinematicChain& chain) {
  if (args.initial_position.empty()) return {};
  if (args.initial_position.size() != chain.joints().size()) {
    throw std::invalid_argument("--initial-position: " + std::to_string(args.initial_position.size()) +
                                " values for the " + std::to_string(chain.joints().size()) + " joints of " +
                                chain.model_name());
  }
  std::vector<double> q;
  for (std::size_t i = 0; i < chain.joints().size(); ++i) {
    const double v = args.initial_position[i];
    if (!std::isfinite(v)) throw std::invalid_argument("--initial-position[" + std::to_string(i) + "]: must be finite");
    q.push_back(chain.joints()[i].is_prismatic() ? v : v * std::numbers::pi / 180.0);
  }
  return q;
}

std::unique_ptr<hardware::AxisDevice> make_arm(const BridgeArgs& args, const solver::KinematicChain& chain) {
  auto axes = hardware::ArmAxes(chain);
  if (args.device == "mock") {
    if (!args.config.empty()) throw std::invalid_argument("--config: only for --device sim");
    hardware::LoopbackOptions options;
    options.initial_position = initial_position(args, chain);
    return std::make_unique<hardware::LoopbackDevice>(std::move(axes), options);
  }
  if (args.device != "sim") throw std::invalid_argument("--device = " + args.device + ": must be sim or mock");
  const std::string config = args.config.empty() ? (models_dir() / "hitl_4dof.pid.yaml").string() : args.config;
  return std::make_unique<hardware::SimulatedArm>(std::move(axes), hardware::LoadSimulatedArmConfig(config, args.preset),
                                                  initial_position(args, chain));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int bridge(const BridgeArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options("bridge");
  if (!(args.rate_hz >= 1.0 && args.rate_hz <= 2000.0)) {
    throw std::invalid_argument("--rate = " + std::to_string(args.rate_hz) + ": must be in [1, 2000] Hz");
  }
  if (!(args.watchdog_s > 0.0 && args.watchdog_s <= 10.0)) {
    throw std::invalid_argument("--watchdog = " + std::to_string(args.watchdog_s) + ": must be in (0, 10] s");
  }
  const auto chain = args.model.chain();
  auto arm = make_arm(args, chain);
  std::unique_ptr<hardware::AxisDevice> gantry;
  if (args.gantry) {
    const hardware::GantryConfig g;
    if (args.device == "mock") {
      gantry = std::make_unique<hardware::LoopbackDevice>(hardware::GantryAxes(g));
    } else {
      gantry = hardware::MakeSimulatedGantry(g, Eigen::Vector3d::Zero());
    }
  }

  sigset_t signals = block_stop_signals();
  transport::Participant participant(dds, "dockplan bridge");
  const auto t0 = std::chrono::steady_clock::now();
  hardware::BridgeOptions options;
  options.gate.watchdog_s = args.watchdog_s;
  options.gate.extrapolate = !args.zero_order_hold;
  // Stamps in wall-clock time, the watchdog and the devices on the steady clock since start.
  options.stamp_offset_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::atomic<std::uint64_t> reported{0};
  options.on_refused = [&reported](const std::string& why) {
    const auto n = ++reported;
    if (n <= 10 || n % 100 == 0) std::fprintf(stderr, "dockplan bridge: setpoint %llu refused: %s\n",
                                              static_cast<unsigned long long>(n), why.c_str());
  };
  hardware::ArmBridge arm_bridge(participant, *arm, options);
  std::unique_ptr<hardware::GantryBridge> gantry_bridge;
  if (gantry) gantry_bridge = std::make_unique<hardware::GantryBridge>(participant, *gantry, options);
  if (auto r = arm_bridge.start(0.0); !r.ok()) throw std::runtime_error("arm: " + r.message);
  if (gantry_bridge) {
    if (auto r = gantry_bridge->start(0.0); !r.ok()) throw std::runtime_error("gantry: " + r.message);
  }
  std::fprintf(stderr,
               "dockplan bridge: %s arm (%s, %d joints)%s at %g Hz, watchdog %g s, on %s; SIGINT/SIGTERM stops\n",
               args.device.c_str(), chain.model_name().c_str(), chain.dof(), gantry ? " and gantry" : "",
               args.rate_hz, args.watchdog_s, args.dds.describe().c_str());

  std::atomic<bool> stop{false};
  std::thread loop([&] {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / args.rate_hz));
    auto next = t0;
    double last = 0.0;
    bool was_holding = true;
    while (!stop) {
      next += period;
      std::this_thread::sleep_until(next);
      const double now = seconds_since(t0);
      if (auto r = arm_bridge.cycle(now, now - last); !r.ok()) {
        std::fprintf(stderr, "dockplan bridge: arm: %s\n", r.message.c_str());
      }
      if (gantry_bridge) gantry_bridge->cycle(now, now - last);
      last = now;
      const bool holding = arm_bridge.core().gate().holding();
      if (holding != was_holding) {
        std::fprintf(stderr, "dockplan bridge: %.3f s: %s\n", now,
                     holding ? "no valid setpoint within the watchdog: holding" : "setpoints streaming");
        was_holding = holding;
      }
    }
  });
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  stop = true;
  loop.join();
  arm_bridge.stop();
  if (gantry_bridge) gantry_bridge->stop();
  const auto c = arm_bridge.counters();
  std::fprintf(stderr,
               "dockplan bridge: %s: stopped after %llu %s; setpoints %llu received, %llu refused; %llu "
               "watchdog %s, %llu device %s\n",
               signal_number == SIGINT ? "SIGINT" : "SIGTERM", static_cast<unsigned long long>(c.cycles),
               c.cycles == 1 ? "cycle" : "cycles", static_cast<unsigned long long>(c.received),
               static_cast<unsigned long long>(c.refused), static_cast<unsigned long long>(c.holds),
               c.holds == 1 ? "hold" : "holds", static_cast<unsigned long long>(c.device_errors),
               c.device_errors == 1 ? "error" : "errors");
  return 0;
}

}  // namespace

Command add_bridge_command(CLI::App& app) {
  auto args = std::make_shared<BridgeArgs>();
  CLI::App* sub = app.add_subcommand("bridge", "Hardware bridge: joint setpoints over DDS to a device, joint states back");
  sub->add_option("--device", args->device, "Device: sim (simulated arm) or mock (loopback: echoes commands)")
      ->capture_default_str();
  sub->add_option("--config", args->config,
                  "simulated-arm file: PID presets and actuator (default: models/hitl_4dof.pid.yaml)");
  sub->add_option("--preset", args->preset, "PID preset from --config (default: the file's `preset`)");
  add_model_flags(sub, &args->model, "URDF of the arm: joint names and limits");
  sub->add_option("--rate", args->rate_hz, "bridge cycle rate, Hz")->capture_default_str();
  sub->add_option("--watchdog", args->watchdog_s, "hold when no valid setpoint came for this long, s")
      ->capture_default_str();
  sub->add_flag("--gantry", args->gantry, "also bridge a gantry (rt/dockplan/gantry_setpoint, gantry_state)");
  sub->add_flag("--zero-order-hold", args->zero_order_hold,
                "between setpoints keep the last position (default: advance it by the setpoint's velocity)");
  sub->add_option("--initial-position", args->initial_position,
                  "start joint positions of the device, deg (m for prismatic joints), in the URDF's joint order "
                  "(default: every joint at 0 clamped into its limits)");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return bridge(*args); }};
}

}  // namespace dockplan::apps
