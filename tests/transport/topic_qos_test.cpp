// The service topics' reliability timing and the DDS-Security session-key property, as the QoS
// Fast DDS gets them (no participant).

#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <gtest/gtest.h>

#include "dockplan/transport/participant_security.hpp"
#include "dockplan/transport/topic_qos.hpp"

namespace dockplan {
namespace {

namespace dds = eprosima::fastdds::dds;

double seconds(const eprosima::fastrtps::Duration_t& d) { return d.seconds + d.nanosec * 1e-9; }

std::string property(const eprosima::fastrtps::rtps::PropertyPolicy& policy, const std::string& name) {
  for (const auto& p : policy.properties()) {
    if (p.name() == name) return p.value();
  }
  return "";
}

TEST(ServiceQos, ReadersAnswerHeartbeatsEvery20msAndWritersRepeatThemEvery50ms) {
  for (const transport::TopicQos& topic : {transport::qos::kService, transport::qos::kServiceReply}) {
    const dds::DataWriterQos writer = transport::WriterQos(topic);
    const dds::DataReaderQos reader = transport::ReaderQos(topic);
    EXPECT_DOUBLE_EQ(seconds(writer.reliable_writer_qos().times.heartbeatPeriod), 0.05);
    EXPECT_NEAR(seconds(reader.reliable_reader_qos().times.heartbeatResponseDelay), 0.02, 1e-9);
    EXPECT_EQ(writer.history().kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(writer.history().depth, 256);
    EXPECT_EQ(reader.history().depth, 256);
    EXPECT_EQ(writer.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  }
}

TEST(ServiceQos, TheReplyWriterIsTheServiceQosWithManualLiveliness) {
  const dds::DataWriterQos reply = transport::WriterQos(transport::qos::kServiceReply);
  EXPECT_EQ(reply.liveliness().kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_EQ(transport::WriterQos(transport::qos::kService).liveliness().kind, dds::AUTOMATIC_LIVELINESS_QOS);
}

TEST(ServiceQos, StreamsKeepFastDdsHeartbeatDefaults) {
  const dds::DataWriterQos status = transport::WriterQos(transport::qos::kStatus);
  EXPECT_DOUBLE_EQ(seconds(status.reliable_writer_qos().times.heartbeatPeriod), 3.0);
  const dds::DataReaderQos reader = transport::ReaderQos(transport::qos::kStatus);
  EXPECT_NEAR(seconds(reader.reliable_reader_qos().times.heartbeatResponseDelay), 0.005, 1e-9);
}

// Fast DDS 2.9's best-effort writer also sends to a same-host reader's UDP locators (every sample
// twice); its reliable writer does not. So best-effort topics have reliable writers and
// best-effort readers: best effort on the wire, one copy through shared memory.
TEST(StreamQos, BestEffortTopicsHaveReliableWritersAndBestEffortReaders) {
  for (const transport::TopicQos& topic : {transport::qos::kStream, transport::qos::kStreamReader, transport::qos::kState}) {
    ASSERT_FALSE(topic.reliable);
    EXPECT_EQ(transport::WriterQos(topic).reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(transport::ReaderQos(topic).reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(transport::WriterQos(topic).history().depth, 1);
  }
  EXPECT_EQ(transport::ReaderQos(transport::qos::kStatus).reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
}

TEST(SessionKeys, EveryEndpointDerivesAKeyPer2To20AesBlocks) {
  const std::string name(transport::kSessionKeyBlocksProperty);
  for (const transport::TopicQos& topic : {transport::qos::kService, transport::qos::kStream, transport::qos::kStatus}) {
    EXPECT_EQ(property(transport::WriterQos(topic).properties(), name), "1048576");
    EXPECT_EQ(property(transport::ReaderQos(topic).properties(), name), "1048576");
  }
}

}  // namespace
}  // namespace dockplan
