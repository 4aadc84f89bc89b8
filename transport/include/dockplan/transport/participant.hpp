#pragma once
// The one place DDS participants come from (docs/design.md "DDS interface"): the built-in loopback
// profile keeps every byte on this host; a deployment passes its own XML profile instead.

#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantQos;
class Publisher;
class Subscriber;
class Topic;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace dockplan::transport {

/// A DDS call failed or an option is invalid; the message names the entity, the option or the
/// return code.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which transports the built-in loopback profile enables.
enum class LoopbackTransport {
  kSharedMemory,  ///< shared memory for data between local peers, UDPv4 on 127.0.0.1 beside it
  kUdp,           ///< UDPv4 on 127.0.0.1 only (no /dev/shm segments at all)
};
/// "shm" or "udp"; throws TransportError naming `transport` and the value otherwise.
LoopbackTransport ParseLoopbackTransport(const std::string& name);
const char* to_string(LoopbackTransport transport);

/// How to build a participant; defaults in brackets.
struct ParticipantOptions {
  int domain_id = 0;          ///< DDS domain, [0, 232] (UDP port arithmetic) [0]
  std::string profile_file;   ///< Fast DDS XML profiles file; empty: the loopback profile [""]
  /// Participant profile (profile_name attribute) in profile_file ["dockplan_participant"].
  std::string profile_name = "dockplan_participant";
  /// DDS-Security: an SROS2 enclave folder (transport/participant_security.hpp, docs/security.md);
  /// its checked files turn on authentication, access control and encryption, with either
  /// profile. Empty: no security [""].
  std::string security_dir;
  /// The rest applies to the loopback profile only (an XML profile says its own).
  LoopbackTransport transport = LoopbackTransport::kSharedMemory;  ///< [kSharedMemory]
  /// Participants per host that unicast discovery on 127.0.0.1 can find (Fast DDS's
  /// maxInitialPeersRange, default 4 is too few for tests with many participants) [32].
  std::uint32_t max_participants_per_host = 32;
  /// How long a peer that went silent (a killed process) stays matched, s [3].
  double lease_duration_s = 3.0;
  /// Participant announcement period, s; must be below lease_duration_s [1].
  double announcement_period_s = 1.0;
  /// Shared-memory segment per participant, bytes: room for several of the largest samples [4 MiB].
  std::uint32_t shm_segment_bytes = 4u << 20;
};

/// The participant QoS of the built-in loopback profile: builtin transports off, SHM (unless
/// kUdp) + UDPv4 whitelisted to 127.0.0.1, unicast discovery with initial peer 127.0.0.1.
/// Throws TransportError naming the option on an invalid value.
eprosima::fastdds::dds::DomainParticipantQos LoopbackParticipantQos(
    const ParticipantOptions& options, const std::string& name);

/// The participant QoS of options.profile_name in options.profile_file (Fast DDS XML). Throws
/// TransportError naming the file or the profile when it cannot be used.
eprosima::fastdds::dds::DomainParticipantQos ProfileParticipantQos(const ParticipantOptions& options);

/// A participant with one publisher and one subscriber, owning every entity created from it.
/// Destruction deletes them all (which is what removes its /dev/shm segments). Not copyable.
class Participant {
 public:
  /// Throws TransportError when the domain, the profile file or the profile is bad.
  Participant(const ParticipantOptions& options, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  /// The enclave folder DDS-Security runs with; empty when it is off.
  const std::string& enclave() const { return enclave_; }

  /// The topic of that name, created (and its type registered) on first use. type is taken over.
  /// Throws TransportError when the name is taken by another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TopicDataType* type);

  /// The one T of this participant under key: made by make() (returning std::shared_ptr<T>) on
  /// first use, shared while anyone holds it, made anew after the last holder let it go. Holders
  /// must let go before the participant is destroyed. (ServiceClients of one service share their
  /// reply reader this way.)
  template <class T, class Make>
  std::shared_ptr<T> shared(const std::string& key, Make&& make) {
    const std::lock_guard lock(shared_mutex_);
    std::weak_ptr<void>& slot = shared_[key];
    if (auto existing = slot.lock()) return std::static_pointer_cast<T>(existing);
    std::shared_ptr<T> made = make();
    slot = made;
    return made;
  }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  int domain_id_ = 0;
  std::string enclave_;
  int participant_id_ = -1;  // chosen by the factory (see participant.cpp), -1 when the profile set it
  std::mutex shared_mutex_;
  std::unordered_map<std::string, std::weak_ptr<void>> shared_;
};

/// Validates options (domain range, profile file exists, periods, security folder exists) and
/// throws TransportError naming the field and the value.
void Validate(const ParticipantOptions& options);

/// options with security_dir resolved to the enclave of `role` ("planner", "bridge", "operator",
/// "vehicle"): a security_dir that is an enclave stays; a keystore folder gives its `role`
/// sub-folder (ResolveEnclave). Unchanged without security.
ParticipantOptions ForEnclave(ParticipantOptions options, const std::string& role);

}  // namespace dockplan::transport
