#pragma once
// A fastddsgen type support that drops malformed samples instead of ending the process.
//
// The generated PubSubType::deserialize catches only fastcdr's NotEnoughMemoryException; a
// payload with a bad encapsulation header (or any other fastcdr refusal, BadParamException among
// them) escapes it, through Fast DDS's reader thread, to std::terminate. Any participant on the
// domain could then kill a dockplan reader with one datagram (found by the dds_samples fuzz
// target). Returning false makes Fast DDS discard the sample, as for any undecodable payload.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace dockplan::transport {

template <class PubSubType>
class CheckedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace dockplan::transport
