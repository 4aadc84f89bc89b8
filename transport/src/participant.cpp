// The participant factory: the loopback profile, or a user's XML profile.

#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/participant_security.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace dockplan::transport {
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The UDP port arithmetic of the RTPS spec (7400 + 250·domain + ...) leaves room for 233 domains.
constexpr int kMaxDomainId = 232;

eprosima::fastrtps::Duration_t duration(double seconds) {
  const double whole = std::floor(seconds);
  return {static_cast<int32_t>(whole), static_cast<uint32_t>((seconds - whole) * 1e9)};
}

// Fast DDS 2.9 numbers a process's participants 0, 1, 2, … and never reuses a number (fixed in
// 2.10), and a participant's discovery port follows from its number. With unicast discovery
// over a range of max_participants_per_host numbers, a process that creates and deletes
// participants (a restarted service, a test suite) would soon have only unreachable ones. So the
// factory picks the smallest number this process has free; a number another process holds
// already is skipped by Fast DDS itself (it moves to the next free port).
class ParticipantIds {
 public:
  // `usable(id)` vetoes an id this process has free (see LeftByADeadListener); when every id up
  // to `max_ids` is vetoed, the smallest free one is taken all the same.
  int acquire(int max_ids, const std::function<bool(int)>& usable) {
    std::lock_guard lock(mutex_);
    int first_free = -1;
    for (int id = 0; id < max_ids; ++id) {
      if (used_.count(id) != 0) continue;
      if (first_free < 0) first_free = id;
      if (usable(id)) return take(id);
    }
    int id = first_free >= 0 ? first_free : max_ids;
    while (used_.count(id) != 0) ++id;
    return take(id);
  }
  void release(int id) {
    std::lock_guard lock(mutex_);
    used_.erase(id);
  }

 private:
  int take(int id) {
    used_.insert(id);
    return id;
  }

  std::mutex mutex_;
  std::set<int> used_;
};

ParticipantIds& participant_ids() {
  static ParticipantIds ids;
  return ids;
}

// True when /dev/shm holds the shared-memory port `port` of a listener that is gone (a killed
// process's, or one Fast DDS left behind): its file exists and nobody holds its listener lock.
// Fast DDS 2.9 replaces such a port with a new segment of the same name when a new participant
// takes the number, but a sender that had the old one open keeps writing into the old segment,
// which nobody reads: a service would never again reach a bridge restarted on the port of the
// one that was killed (seen: a client created after a killed one got no reply at all). So the
// factory does not hand out the participant ids of such ports while others are free.
bool LeftByADeadListener(std::uint32_t port) {
  const std::string path = "/dev/shm/fastrtps_port" + std::to_string(port);
  if (!std::filesystem::exists(path)) return false;
  const int fd = ::open((path + "_el").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // held by a live listener otherwise
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

// Participant `id`'s unicast ports (metatraffic, then user data), which the shared-memory
// transport uses as its port numbers too.
bool PortsOfAGoneListener(const rtps::PortParameters& ports, int domain, int id) {
  const auto d = static_cast<uint32_t>(domain);
  const std::uint32_t metatraffic = ports.getUnicastPort(d, static_cast<uint32_t>(id));
  const std::uint32_t user = metatraffic - ports.offsetd1 + ports.offsetd3;
  return LeftByADeadListener(metatraffic) || LeftByADeadListener(user);
}

}  // namespace

LoopbackTransport ParseLoopbackTransport(const std::string& name) {
  if (name == "shm") return LoopbackTransport::kSharedMemory;
  if (name == "udp") return LoopbackTransport::kUdp;
  throw TransportError("transport: '" + name + "' is neither 'shm' nor 'udp'");
}

const char* to_string(LoopbackTransport transport) {
  return transport == LoopbackTransport::kSharedMemory ? "shm" : "udp";
}

void Validate(const ParticipantOptions& options) {
  if (!options.security_dir.empty() && !std::filesystem::is_directory(options.security_dir)) {
    throw TransportError("security: '" + options.security_dir + "' is not a folder");
  }
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw TransportError("domain: " + std::to_string(options.domain_id) + " is outside [0, " +
                         std::to_string(kMaxDomainId) + "]");
  }
  if (!options.profile_file.empty()) {
    if (!std::filesystem::is_regular_file(options.profile_file)) {
      throw TransportError("dds-profile: " + options.profile_file + ": no such file");
    }
    if (options.profile_name.empty()) throw TransportError("dds-profile-name: empty");
    return;
  }
  if (options.max_participants_per_host < 1 || options.max_participants_per_host > 120) {
    throw TransportError("max_participants_per_host: " +
                         std::to_string(options.max_participants_per_host) +
                         " is outside [1, 120]");
  }
  if (!(options.lease_duration_s > 0.0) || !(options.announcement_period_s > 0.0) ||
      !(options.announcement_period_s < options.lease_duration_s)) {
    throw TransportError("announcement_period_s: " + std::to_string(options.announcement_period_s) +
                         " must be positive and below lease_duration_s " +
                         std::to_string(options.lease_duration_s));
  }
  if (options.shm_segment_bytes < (64u << 10)) {
    throw TransportError("shm_segment_bytes: " + std::to_string(options.shm_segment_bytes) +
                         " is below 64 KiB");
  }
}

dds::DomainParticipantQos LoopbackParticipantQos(const ParticipantOptions& options,
                                                 const std::string& name) {
  Validate(options);
  dds::DomainParticipantQos qos;
  qos.name(name);
  // The builtin transports announce over multicast on every interface: never use them here.
  qos.transport().use_builtin_transports = false;
  if (options.transport == LoopbackTransport::kSharedMemory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(options.shm_segment_bytes);
    shm->maxInitialPeersRange = options.max_participants_per_host;
    qos.transport().user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");  // 2.9 takes addresses, not interface names
  udp->maxInitialPeersRange = options.max_participants_per_host;
  qos.transport().user_transports.push_back(udp);

  // Unicast discovery on loopback; port 0 lets Fast DDS expand the peer over the participant ids.
  rtps::Locator_t peer;
  peer.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.push_back(peer);
  builtin.avoid_builtin_multicast = true;
  builtin.discovery_config.leaseDuration = duration(options.lease_duration_s);
  builtin.discovery_config.leaseDuration_announcementperiod =
      duration(options.announcement_period_s);
  return qos;
}

dds::DomainParticipantQos ProfileParticipantQos(const ParticipantOptions& options) {
  Validate(options);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("dds-profile: '" + options.profile_file +
                         "' is not a valid Fast DDS XML profiles file");
  }
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile_name, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw TransportError("dds-profile-name: '" + options.profile_file +
                         "' has no participant profile named '" + options.profile_name + "'");
  }
  return qos;
}

namespace {

// Fast DDS logs to stdout by default, where a warning at shutdown (security plugins have some)
// would land inside a command's --json output. Every kind goes to stderr instead, once per process.
void log_fast_dds_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto consumer = std::make_unique<dds::StdoutErrConsumer>();
    consumer->stderr_threshold(dds::Log::Kind::Info);
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::move(consumer));
  });
}

// Fast DDS 2.9 hands samples between endpoints of one process directly (intraprocess delivery),
// and there a volatile reliable reader that matched a busy writer late can receive nothing from it
// for good: seen as one of four in-process plan clients getting none of the ~750 replies its
// matched reader was sent (1 run in ~40 under load; 0 in 400 with delivery off). Everything goes
// through the transports instead (shared memory for endpoints of one host), as between processes.
// Set once, after the default profiles file (if any) was read; a user's XML profile that sets
// <library_settings> is read later and wins.
void deliver_through_transports() {
  static std::once_flag once;
  std::call_once(once, [] {
    dds::DomainParticipantFactory::get_instance()->load_profiles();
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  });
}

}  // namespace

Participant::Participant(const ParticipantOptions& options, const std::string& name)
    : domain_id_(options.domain_id) {
  Validate(options);
  log_fast_dds_to_stderr();
  deliver_through_transports();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (options.profile_file.empty()) {
    qos = LoopbackParticipantQos(options, name);
  } else {
    qos = ProfileParticipantQos(options);
    if (qos.name().to_string().empty()) qos.name(name);
  }
  if (!options.security_dir.empty()) {
    AddSecurity(CheckEnclave(options.security_dir), &qos);
    enclave_ = options.security_dir;
  }
  if (qos.wire_protocol().participant_id < 0) {
    const bool shm = options.profile_file.empty() && options.transport == LoopbackTransport::kSharedMemory;
    participant_id_ = participant_ids().acquire(static_cast<int>(options.max_participants_per_host), [&](int id) {
      return !shm || !PortsOfAGoneListener(qos.wire_protocol().port, options.domain_id, id);
    });
    qos.wire_protocol().participant_id = participant_id_;
  }
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(options.domain_id), qos);
  if (participant_ == nullptr) {
    if (participant_id_ >= 0) participant_ids().release(participant_id_);
    throw TransportError("participant '" + name + "': Fast DDS refused to create it on domain " +
                         std::to_string(options.domain_id) +
                         (enclave_.empty()
                              ? std::string(" (transport or profile settings; Fast DDS logs errors only)")
                              : " (DDS-Security with enclave '" + enclave_ +
                                    "' passed dockplan's checks; Fast DDS logs errors only)"));
  }
  dds::PublisherQos publisher_qos;
  dds::SubscriberQos subscriber_qos;
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    if (participant_id_ >= 0) participant_ids().release(participant_id_);
    throw TransportError("participant '" + name + "': could not create its publisher/subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  if (participant_id_ >= 0) participant_ids().release(participant_id_);
}

ParticipantOptions ForEnclave(ParticipantOptions options, const std::string& role) {
  if (!options.security_dir.empty()) options.security_dir = ResolveEnclave(options.security_dir, role);
  return options;
}

dds::Topic* Participant::topic(const std::string& name, dds::TopicDataType* type) {
  dds::TypeSupport support(type);
  const std::string type_name = support.get_type_name();
  if (dds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    if (existing->get_type_name() != type_name) {
      throw TransportError("topic '" + name + "': already used with type " +
                           existing->get_type_name() + ", not " + type_name);
    }
    return static_cast<dds::Topic*>(existing);
  }
  if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("type " + type_name + ": registration failed (a different type of that name?)");
  }
  dds::TopicQos topic_qos;
  dds::Topic* topic = participant_->create_topic(name, type_name, topic_qos);
  if (topic == nullptr) throw TransportError("topic '" + name + "': creation failed");
  return topic;
}

}  // namespace dockplan::transport
