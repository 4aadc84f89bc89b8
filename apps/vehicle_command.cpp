// dockplan vehicle: a scripted vehicle for trying the docking service without a real AUV or the
// simulator: publishes rt/dockplan/auv_state of a vehicle that travels along one approach path at
// a constant approach speed and drifts sideways at a constant lateral speed (the paper's "linear
// current"), stamped on the system clock, until its duration is up or SIGINT/SIGTERM.

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/msg/AuvStatePubSubTypes.h"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/stamp.hpp"
#include "dockplan/transport/topic.hpp"
#include "model_flags.hpp"
#include "scripted_vehicle.hpp"
#include "stop_signals.hpp"

namespace dockplan::apps {
namespace {

struct VehicleArgs {
  ModelFlags model;
  std::string reference_link = "base_link";
  double heading_deg = 180.0;
  double pitch_deg = 0.0;
  std::vector<double> offset_m{0.0, 0.0};
  double start_s_m = -3.0;
  double speed_mps = 0.2;
  double lateral_speed_mps = 0.0;
  double rate_hz = 10.0;
  double duration_s = 120.0;
  double position_sigma_m = 0.0;
  DdsFlags dds;
};

void check(const VehicleArgs& a) {
  auto positive = [](double value, const char* flag, double most) {
    if (!(value > 0.0 && value <= most)) {
      throw std::invalid_argument(std::string(flag) + " = " + std::to_string(value) +
                                  ": must be in (0, " + std::to_string(most) + "]");
    }
  };
  positive(a.speed_mps, "--speed", 5.0);
  positive(a.rate_hz, "--rate", 1000.0);
  positive(a.duration_s, "--duration", 86400.0);
  if (!(std::abs(a.lateral_speed_mps) <= 5.0)) {
    throw std::invalid_argument("--lateral-speed = " + std::to_string(a.lateral_speed_mps) + ": |value| must be <= 5 m/s");
  }
  if (!(std::isfinite(a.start_s_m) && std::abs(a.start_s_m) <= 1000.0)) {
    throw std::invalid_argument("--start-s = " + std::to_string(a.start_s_m) + ": must be in [-1000, 1000] m");
  }
  if (!(a.position_sigma_m >= 0.0 && a.position_sigma_m <= 10.0)) {
    throw std::invalid_argument("--position-sigma = " + std::to_string(a.position_sigma_m) + ": must be in [0, 10] m");
  }
  for (double o : a.offset_m) {
    if (!std::isfinite(o)) throw std::invalid_argument("--offset: values must be finite");
  }
}

int run(const VehicleArgs& args) {
  check(args);
  const auto direction = solver::ApproachDirection::FromDegrees(args.heading_deg, args.pitch_deg);
  const auto chain = args.model.chain();
  const Eigen::Vector3d p_DR = chain.X_R_fixed(args.reference_link).translation();
  const transport::ParticipantOptions dds = args.dds.options("vehicle");

  sigset_t signals = block_stop_signals();
  transport::Participant participant(dds, "dockplan vehicle");
  transport::Writer<msg::AuvStatePubSubType> writer(participant, transport::topics::kAuvState,
                                                    transport::qos::kStream);
  std::fprintf(stderr,
               "dockplan vehicle: path heading %g deg pitch %g deg offset (%g, %g) m, from s = %g m "
               "at %g m/s, drifting %g m/s to the vehicle's left; %g Hz on %s\n",
               args.heading_deg, args.pitch_deg, args.offset_m[0], args.offset_m[1], args.start_s_m,
               args.speed_mps, args.lateral_speed_mps, args.rate_hz, args.dds.describe().c_str());

  const ScriptedVehicle script{direction, p_DR, args.offset_m[0], args.offset_m[1], args.start_s_m,
                               args.speed_mps, args.lateral_speed_mps, 0.0, 20.0};
  const std::string source = args.position_sigma_m > 0.0 ? "scripted-noisy" : "scripted";
  const double variance = std::max(args.position_sigma_m * args.position_sigma_m, 1e-6);
  std::mt19937_64 random(1);
  std::normal_distribution<double> noise(0.0, args.position_sigma_m);
  msg::AuvState message;
  const double t0 = transport::WallClockSeconds();
  const auto period = std::chrono::duration<double>(1.0 / args.rate_hz);
  auto next = std::chrono::steady_clock::now();
  timespec zero{0, 0};
  for (;;) {
    const double t = transport::WallClockSeconds() - t0;
    if (t > args.duration_s || sigtimedwait(&signals, nullptr, &zero) > 0) break;
    planner::docking::VehicleStateSample sample = script.at(t, t0 + t, source);
    if (args.position_sigma_m > 0.0) {
      sample.p_DV += Eigen::Vector3d(noise(random), noise(random), noise(random));
      for (int k = 0; k < 3; ++k) sample.covariance[static_cast<std::size_t>(7 * k)] = variance;
    }
    transport::ToAuvState(sample, &message);
    writer.write(message);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::fprintf(stderr, "dockplan vehicle: stopped\n");
  return 0;
}

}  // namespace

Command add_vehicle_command(CLI::App& app) {
  auto args = std::make_shared<VehicleArgs>();
  CLI::App* sub = app.add_subcommand(
      "vehicle", "Publish a scripted vehicle's AuvState (straight path, constant drift) for trying the docking service");
  add_model_flags(sub, &args->model, "URDF of the arm (its reference link places the paths)");
  sub->add_option("--reference-link", args->reference_link, "link whose origin is the DS reference point")
      ->capture_default_str();
  sub->add_option("--heading", args->heading_deg, "approach direction's heading, deg")->capture_default_str();
  sub->add_option("--pitch", args->pitch_deg, "approach direction's pitch, deg")->capture_default_str();
  sub->add_option("--offset", args->offset_m, "start path offsets U V on the projection plane, m")
      ->expected(2)->capture_default_str();
  sub->add_option("--start-s", args->start_s_m, "along-path start position (negative: before the projection plane), m")
      ->capture_default_str();
  sub->add_option("--speed", args->speed_mps, "approach speed along the path, m/s")->capture_default_str();
  sub->add_option("--lateral-speed", args->lateral_speed_mps,
                  "drift speed across the path (along h, the vehicle's left), m/s")
      ->capture_default_str();
  sub->add_option("--rate", args->rate_hz, "samples per second, Hz")->capture_default_str();
  sub->add_option("--duration", args->duration_s, "stop after this long, s")->capture_default_str();
  sub->add_option("--position-sigma", args->position_sigma_m, "Gaussian position noise per axis, m (0: exact)")
      ->capture_default_str();
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return run(*args); }};
}

}  // namespace dockplan::apps
