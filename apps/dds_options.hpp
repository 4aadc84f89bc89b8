#pragma once
// The DDS flags every networked command shares: --domain, --dds-profile, --dds-profile-name,
// --transport, --security. They fill a transport::ParticipantOptions.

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
  std::string security;  ///< enclave or keystore folder; empty: DDS-Security off

  /// The options for a command that runs several roles: security_dir as given (each participant
  /// takes its role's enclave with transport::ForEnclave).
  transport::ParticipantOptions options() const {
    transport::ParticipantOptions options;
    options.domain_id = domain;
    options.profile_file = profile_file;
    options.profile_name = profile_name;
    options.transport = transport::ParseLoopbackTransport(transport);
    options.security_dir = security;
    transport::Validate(options);
    return options;
  }
  /// The options for a command of one role ("planner", "bridge", "operator", "vehicle").
  transport::ParticipantOptions options(const std::string& role) const {
    return transport::ForEnclave(options(), role);
  }
  /// What a person needs to know about where a command listens.
  std::string describe() const {
    return "domain " + std::to_string(domain) +
           (profile_file.empty() ? ", loopback " + transport : ", profile " + profile_file) +
           (security.empty() ? std::string() : ", DDS-Security " + security);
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
  sub->add_option("--security", flags->security,
                  "DDS-Security (authentication, access control, encryption): an SROS2 enclave folder, "
                  "or a keystore's enclaves folder to take this command's enclave from (see "
                  "scripts/make-security.sh and docs/security.md); every peer must run with one");
}

}  // namespace dockplan::apps
