#pragma once
// The QoS of each row of docs/dds-interface.md's topic table, and the topic names (ROS 2's mapping: rt/ for
// topics, rq/ + rr/ for services), so every writer and reader of a topic agrees.

#include <string_view>

namespace eprosima::fastdds::dds {
class DataReaderQos;
class DataWriterQos;
}  // namespace eprosima::fastdds::dds

namespace dockplan::transport {

namespace topics {
inline constexpr std::string_view kAuvState = "rt/dockplan/auv_state";
inline constexpr std::string_view kPlanRequest = "rq/dockplan/planRequest";
inline constexpr std::string_view kPlanReply = "rr/dockplan/planReply";
inline constexpr std::string_view kCommandRequest = "rq/dockplan/commandRequest";
inline constexpr std::string_view kCommandReply = "rr/dockplan/commandReply";
inline constexpr std::string_view kJointSetpoint = "rt/dockplan/joint_setpoint";
inline constexpr std::string_view kJointStates = "rt/dockplan/joint_states";
inline constexpr std::string_view kGantrySetpoint = "rt/dockplan/gantry_setpoint";
inline constexpr std::string_view kGantryState = "rt/dockplan/gantry_state";
inline constexpr std::string_view kDockingStatus = "rt/dockplan/docking_status";
}  // namespace topics

/// The QoS a topic is written and read with. Data sharing is always off: it leaves
/// fast_datasharing_* segments behind a killed process and gains nothing for our sample sizes.
struct TopicQos {
  /// RELIABLE, else BEST_EFFORT [true]. A best-effort topic's writer offers RELIABLE all the
  /// same (see WriterQos): its readers request BEST_EFFORT, so delivery is best effort.
  bool reliable = true;
  bool transient_local = false; ///< TRANSIENT_LOCAL (late joiners get the last samples), else
                                ///< VOLATILE [false]
  int depth = 10;               ///< KEEP_LAST depth, samples [10]
  double deadline_s = 0.0;      ///< offered/requested deadline, s; 0 = none [0]
  double liveliness_lease_s = 0.0;  ///< AUTOMATIC liveliness lease, s; 0 = infinite [0]
  /// Liveliness MANUAL_BY_TOPIC instead of AUTOMATIC (with liveliness_lease_s > 0): the writer's
  /// assert_liveliness() then sends a heartbeat to every matched reader at once [false].
  bool manual_liveliness = false;
  /// Reliable readers: how long a reader waits after a HEARTBEAT before it answers with an
  /// ACKNACK, s; 0 = Fast DDS's 5 ms [0]. A KEEP_LAST writer's history is full after `depth`
  /// samples, and from then on Fast DDS piggybacks a HEARTBEAT on every sample it writes.
  double heartbeat_response_delay_s = 0.0;
  /// Reliable writers: the period of heartbeats while a sample is unacknowledged, s; 0 = Fast
  /// DDS's 3 s [0]. A writer piggybacks a heartbeat on the samples it writes, so this is what
  /// repairs the loss of a writer's last sample: a client's request, as it waits for the reply
  /// before it asks again.
  double heartbeat_period_s = 0.0;
};

namespace qos {
/// rt/dockplan/auv_state, joint_setpoint as written: a newer sample replaces an old one; the
/// offered deadline lets any reader that asks for one notice a silent stream.
inline constexpr TopicQos kStream{.reliable = false, .transient_local = false, .depth = 1,
                                  .deadline_s = 0.5, .liveliness_lease_s = 0.0};
/// The same streams as this project's readers take them: no requested deadline (compatible with
/// the offered one). Each has its own staleness check (the controller's state timeout, the
/// bridge's watchdog), and a requested deadline's timer is restarted, waking Fast DDS's event
/// thread, at every sample: 1000 times a second on the setpoint stream.
inline constexpr TopicQos kStreamReader{.reliable = false, .transient_local = false, .depth = 1,
                                        .deadline_s = 0.0, .liveliness_lease_s = 0.0};
/// rt/dockplan/joint_states, gantry_*: best effort, keep last 1, no deadline.
inline constexpr TopicQos kState{.reliable = false, .transient_local = false, .depth = 1,
                                 .deadline_s = 0.0, .liveliness_lease_s = 0.0};
/// rq/…Request, rr/…Reply: every request and reply arrives once; none is replayed to a late
/// joiner (a restarted service must not answer old requests). Each writer's heartbeats come with
/// every sample; a reader answers them at most every 20 ms instead of every 5 ms: under load each
/// of 16 clients' request writers was acknowledged 200 times a second, every acknowledgement a
/// message, a wake-up and timer work on both sides. A lost sample is asked for again within
/// 20 ms of the next sample, or of the next heartbeat (every 50 ms) when it was the last one; the
/// depth keeps it that long at the rates a service sees (10 000 replies/s × 20 ms = 200 < 256;
/// with 10, a reply lost under load was gone before it was asked for).
inline constexpr TopicQos kService{.reliable = true, .transient_local = false, .depth = 256,
                                   .deadline_s = 0.0, .liveliness_lease_s = 0.0,
                                   .heartbeat_response_delay_s = 0.02, .heartbeat_period_s = 0.05};
/// rr/…Reply as the service writes it: kService, and liveliness MANUAL_BY_TOPIC so that
/// assert_liveliness() sends a heartbeat on demand (ServiceServer's first reply to another
/// vendor's client needs one, see service.hpp). Readers requesting AUTOMATIC (the default of
/// every vendor and of ROS 2) match it; the lease only sets how long a reader counts the writer
/// alive without a reply (every write asserts it): a day, as nothing reads service liveliness.
inline constexpr TopicQos kServiceReply = [] {
  TopicQos reply = kService;
  reply.liveliness_lease_s = 86400.0;
  reply.manual_liveliness = true;
  return reply;
}();
/// rt/dockplan/docking_status: a late joiner gets the current status. Liveliness AUTOMATIC with
/// a 2 s lease (Fast DDS asserts it every lease/3): a reader sees the planner not alive within
/// 2 s of its process dying or being cut off, before the 3 s participant lease unmatches it.
/// Automatic rather than manual-by-participant: requests are answered on Fast DDS's listener
/// thread and long work (on-demand solves) runs on a thread of its own, so the service has no
/// loop of its own whose stall liveliness should show; a reply that stalls shows as the
/// client's per-request timeout.
inline constexpr TopicQos kStatus{.reliable = true, .transient_local = true, .depth = 1,
                                  .deadline_s = 0.0, .liveliness_lease_s = 2.0};
}  // namespace qos

eprosima::fastdds::dds::DataWriterQos WriterQos(const TopicQos& topic_qos);
eprosima::fastdds::dds::DataReaderQos ReaderQos(const TopicQos& topic_qos);

}  // namespace dockplan::transport
