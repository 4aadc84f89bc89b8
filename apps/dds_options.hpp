#pragma once
// The DDS flags every networked command shares: --domain, --dds-profile, --dds-profile-name,
// --transport. They fill a transport::ParticipantOptions.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "dockplan/transport/participant.hpp"

namespace dockplan::apps {

/// The flags as parsed; participant() validates them and names the bad flag.
struct DdsFlags {
  int domain = 0;
  std::string profile_file;
  std::string profile_name = "dockplan_participant";
  std::string transport = "shm";

  transport::ParticipantOptions options() const {
    transport::ParticipantOptions options;
    options.domain_id = domain;
    options.profile_file = profile_file;
    options.profile_name = profile_name;
    options.transport = transport::ParseLoopbackTransport(transport);
    transport::Validate(options);
    return options;
  }
  /// What a person needs to know about where a command listens.
  std::string describe() const {
    return "domain " + std::to_string(domain) +
           (profile_file.empty() ? ", loopback " + transport : ", profile " + profile_file);
  }
};

inline void add_dds_flags(CLI::App* sub, DdsFlags* flags) {
  sub->add_option("--domain", flags->domain, "DDS domain id, 0-232")->capture_default_str();
  sub->add_option("--dds-profile", flags->profile_file,
                  "Fast DDS XML profiles file for a deployment (default: loopback only; "
                  "see models/dds/vehicle_lan.xml)");
  sub->add_option("--dds-profile-name", flags->profile_name,
                  "participant profile to use from --dds-profile")
      ->capture_default_str();
  sub->add_option("--transport", flags->transport,
                  "loopback transport: shm (shared memory + UDP on 127.0.0.1) or udp (UDP on "
                  "127.0.0.1 only); ignored with --dds-profile")
      ->capture_default_str();
}

}  // namespace dockplan::apps
