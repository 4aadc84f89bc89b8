#include "dockplan/transport/topic_qos.hpp"

#include <cmath>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dockplan/transport/participant_security.hpp"

namespace dockplan::transport {
namespace dds = eprosima::fastdds::dds;

namespace {

eprosima::fastrtps::Duration_t duration(double seconds) {
  const double whole = std::floor(seconds);
  return {static_cast<int32_t>(whole), static_cast<uint32_t>((seconds - whole) * 1e9)};
}

// The policies writers and readers share; QoS is a template parameter since the two classes
// are unrelated types with the same accessors.
template <class Qos>
void apply(const TopicQos& topic_qos, Qos& qos) {
  qos.reliability().kind =
      topic_qos.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      topic_qos.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = topic_qos.depth;
  if (topic_qos.deadline_s > 0.0) qos.deadline().period = duration(topic_qos.deadline_s);
  if (topic_qos.liveliness_lease_s > 0.0) {
    qos.liveliness().kind =
        topic_qos.manual_liveliness ? dds::MANUAL_BY_TOPIC_LIVELINESS_QOS : dds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = duration(topic_qos.liveliness_lease_s);
    qos.liveliness().announcement_period = duration(topic_qos.liveliness_lease_s / 3.0);
  }
  qos.data_sharing().off();
  // Read only when DDS-Security is on; see kSessionKeyBlocks.
  qos.properties().properties().emplace_back(std::string(kSessionKeyBlocksProperty),
                                             std::string(kSessionKeyBlocks));
}

}  // namespace

dds::DataWriterQos WriterQos(const TopicQos& topic_qos) {
  dds::DataWriterQos qos;
  apply(topic_qos, qos);
  // Best-effort topics are written by a RELIABLE writer, read by BEST_EFFORT readers (offered
  // reliable matches requested best effort, and on the wire it is best effort: no heartbeat is
  // owed to a best-effort reader, none is acknowledged). Why: Fast DDS 2.9's best-effort
  // (stateless) writer does not drop a same-host reader's UDP locators as its reliable (stateful)
  // writer does, so every sample also went out over loopback UDP and was received twice (seen:
  // one sendto per setpoint per reader, and the bridge's UDP receive thread woken 1000 times a
  // second at 1 kHz). A ROS 2 subscriber with the default (reliable) QoS now matches too.
  if (!topic_qos.reliable) qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  // Replies go out at once, from the thread that wrote them (no extra hop on the latency path).
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  if (topic_qos.heartbeat_period_s > 0.0) {
    qos.reliable_writer_qos().times.heartbeatPeriod = duration(topic_qos.heartbeat_period_s);
  }
  return qos;
}

dds::DataReaderQos ReaderQos(const TopicQos& topic_qos) {
  dds::DataReaderQos qos;
  apply(topic_qos, qos);
  if (topic_qos.heartbeat_response_delay_s > 0.0) {
    qos.reliable_reader_qos().times.heartbeatResponseDelay =
        duration(topic_qos.heartbeat_response_delay_s);
  }
  return qos;
}

}  // namespace dockplan::transport
