// dockplan command: an operator's docking command to a running `dockplan serve` (START with an
// approach direction, ABORT, RESET), and optionally following the docking status afterwards.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "dockplan/msg/CommandRequest.h"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/stamp.hpp"
#include "dockplan/transport/topic.hpp"

namespace dockplan::apps {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct CommandArgs {
  std::string command;
  double heading_deg = std::nan("");
  double pitch_deg = 0.0;
  double timeout_s = 5.0;
  double follow_s = 0.0;
  bool json = false;
  DdsFlags dds;
};

std::uint8_t command_byte(const std::string& name) {
  if (name == "start") return msg::CommandRequest_Constants::START;
  if (name == "abort") return msg::CommandRequest_Constants::ABORT;
  if (name == "reset") return msg::CommandRequest_Constants::RESET;
  throw std::invalid_argument("command = '" + name + "': must be start, abort or reset");
}

std::string degrees(double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g°", value);
  return buffer;
}

void check(const CommandArgs& args) {
  if (args.command == "start" && !std::isfinite(args.heading_deg)) {
    throw std::invalid_argument("start needs --heading DEG (and --pitch DEG, default 0)");
  }
  if (args.command != "start" && std::isfinite(args.heading_deg)) {
    throw std::invalid_argument("--heading is for start only, not " + args.command);
  }
  // The service checks the request in radians; the flags are degrees: check them here, in them.
  if (args.command == "start" && std::abs(args.heading_deg) > 360.0) {
    throw std::invalid_argument("--heading = " + degrees(args.heading_deg) + ", outside [-360°, 360°]");
  }
  if (!(std::abs(args.pitch_deg) < 90.0)) {
    throw std::invalid_argument("--pitch = " + degrees(args.pitch_deg) +
                                ", outside (-90°, 90°): a path must not be vertical");
  }
  if (!(args.timeout_s > 0.0 && args.timeout_s <= 3600.0)) {
    throw std::invalid_argument("--timeout = " + std::to_string(args.timeout_s) + " s: must be in (0, 3600]");
  }
  if (!(args.follow_s >= 0.0 && args.follow_s <= 86400.0)) {
    throw std::invalid_argument("--follow = " + std::to_string(args.follow_s) + " s: must be in [0, 86400]");
  }
}

bool final_phase(std::uint8_t phase) {
  namespace C = msg::DockingStatus_Constants;
  return phase == C::DOCKED || phase == C::FALLBACK || phase == C::IDLE || phase == C::SHUTDOWN;
}

// Prints every status that changes the phase or the reason, until a final phase or the time is up.
void follow(transport::Participant& participant, double seconds, bool json) {
  transport::Reader<msg::DockingStatusPubSubType> status(participant, transport::topics::kDockingStatus,
                                                        transport::qos::kStatus);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  msg::DockingStatus sample;
  eprosima::fastdds::dds::SampleInfo info;
  std::uint8_t last_phase = 255;
  std::string last_reason;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!status.take(sample, info)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (sample.phase() == last_phase && sample.reason() == last_reason) continue;
    last_phase = sample.phase();
    last_reason = sample.reason();
    if (json) {
      std::cout << nlohmann::json{{"phase", transport::PhaseName(sample.phase())},
                                  {"reason", sample.reason()},
                                  {"tracking_error_m", sample.tracking_error_m()},
                                  {"in_guaranteed_region", sample.in_guaranteed_region()},
                                  {"lateral_speed_mps", sample.lateral_speed_mps()},
                                  {"metric_mps", sample.metric_mps()},
                                  {"time_to_capture_s", sample.time_to_capture_s()},
                                  {"rejected_samples", sample.rejected_samples()}}
                       .dump()
                << std::endl;
    } else {
      std::printf("%-11s %s (tracking error %.3f m, lateral speed %.3f m/s, m(P) %.3f m/s)\n",
                  transport::PhaseName(sample.phase()).c_str(), sample.reason().c_str(),
                  sample.tracking_error_m(), sample.lateral_speed_mps(), sample.metric_mps());
      std::fflush(stdout);
    }
    if (final_phase(sample.phase()) && sample.phase() != msg::DockingStatus_Constants::IDLE) return;
  }
}

int run(const CommandArgs& args) {
  const std::uint8_t command = command_byte(args.command);
  check(args);
  const transport::ParticipantOptions dds = args.dds.options("operator");
  transport::Participant participant(dds, "dockplan command");
  transport::CommandClient client(participant);
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(args.timeout_s));
  const double heading = std::isfinite(args.heading_deg) ? args.heading_deg * kDeg : 0.0;
  const transport::CommandResult result = client.send(command, heading, args.pitch_deg * kDeg, timeout);
  if (result.call != transport::CallStatus::kOk) {
    std::cerr << "dockplan command: no reply from a docking service on " << args.dds.describe()
              << " within " << args.timeout_s << " s (" << transport::to_string(result.call)
              << "): is `dockplan serve` running on that domain?\n";
    return kExitUsage;
  }
  if (args.json) {
    std::cout << nlohmann::json{{"accepted", result.accepted},
                                {"message", result.message},
                                {"phase", transport::PhaseName(result.phase)}}
                     .dump()
              << std::endl;
  } else {
    std::printf("%s %s: %s; phase %s\n", args.command.c_str(), result.accepted ? "accepted" : "refused",
                result.message.c_str(), transport::PhaseName(result.phase).c_str());
  }
  if (result.accepted && args.follow_s > 0.0) follow(participant, args.follow_s, args.json);
  return result.accepted ? kExitOk : kExitNo;
}

}  // namespace

Command add_command_command(CLI::App& app) {
  auto args = std::make_shared<CommandArgs>();
  CLI::App* sub = app.add_subcommand("command", "Send a docking command (start, abort, reset) to dockplan serve");
  sub->add_option("command", args->command, "What to send: start, abort or reset")->required();
  sub->add_option("--heading", args->heading_deg, "With start: the approach direction's heading, deg");
  sub->add_option("--pitch", args->pitch_deg, "With start: the approach direction's pitch, deg")->capture_default_str();
  sub->add_option("--timeout", args->timeout_s, "how long to wait for the reply, s")->capture_default_str();
  sub->add_option("--follow", args->follow_s,
                  "then print the docking status as it changes, for up to this long, s (0: don't)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "one JSON object per line");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return run(*args); }};
}

}  // namespace dockplan::apps
