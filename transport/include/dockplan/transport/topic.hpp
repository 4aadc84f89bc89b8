#pragma once
// Typed writers and readers of one topic, with the QoS of docs/design.md's topic table and their
// matched peers tracked, because Fast DDS 2.9 reports most failures only through return codes and
// matched statuses (info logs are compiled out).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/WriteParams.h>

#include "dockplan/transport/checked_type.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/topic_qos.hpp"

namespace dockplan::transport {

using Guid = eprosima::fastrtps::rtps::GUID_t;

/// The remote endpoints one endpoint is matched with, fed by its listener; waitable.
class MatchedPeers {
 public:
  /// change: +1 matched, -1 unmatched (DDS current_count_change).
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& peer, int change);
  std::size_t count() const;
  bool contains(const Guid& peer) const;
  /// The first matched peer of that participant (GUID prefix), or Guid::unknown().
  Guid of_participant(const eprosima::fastrtps::rtps::GuidPrefix_t& participant) const;
  /// True once at least `count` peers are matched, false when the deadline passed first.
  bool wait_for_count(std::size_t count, std::chrono::steady_clock::time_point deadline) const;
  /// True once `peer` is matched, false when the deadline passed first.
  bool wait_for_peer(const Guid& peer, std::chrono::steady_clock::time_point deadline) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<Guid> peers_;
};

/// The liveliness of the writers a reader is matched with (topics with a liveliness lease,
/// qos::kStatus), fed by the reader's listener; waitable. A writer whose process dies stops
/// asserting liveliness and is reported lost when its lease expires (before its participant's
/// lease removes it); a writer deleted in an orderly way is just no longer alive (not lost).
class WriterLiveliness {
 public:
  struct Counts {
    int alive = 0;               ///< matched writers alive now
    int not_alive = 0;           ///< matched writers whose lease expired, still matched
    std::uint64_t became_alive = 0;  ///< times a writer became alive (first seen or back)
    std::uint64_t lost = 0;          ///< times a writer's lease expired
  };
  void update(const eprosima::fastdds::dds::LivelinessChangedStatus& status);
  Counts counts() const;
  /// True once predicate(counts) holds, false when the deadline passed first.
  bool wait_until(const std::function<bool(const Counts&)>& predicate,
                  std::chrono::steady_clock::time_point deadline) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Counts counts_;
};

/// A DataWriter of one topic and type. PubSubType is a fastddsgen-generated TopicDataType.
template <class PubSubType>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  using Sample = typename PubSubType::type;

  /// Throws TransportError when Fast DDS refuses the writer (QoS inconsistent with the profile).
  /// on_matched, when given, is called (on a Fast DDS discovery thread) with each newly matched
  /// reader's GUID, after matched() counts it.
  Writer(Participant& participant, std::string_view topic_name, const TopicQos& topic_qos,
         std::function<void(const Guid&)> on_matched = {})
      : participant_(participant), on_matched_(std::move(on_matched)) {
    const std::string name(topic_name);
    auto* topic = participant.topic(name, new CheckedType<PubSubType>());
    writer_ = participant.publisher()->create_datawriter(topic, WriterQos(topic_qos), this,
                                                         eprosima::fastdds::dds::StatusMask::
                                                             publication_matched());
    if (writer_ == nullptr) {
      throw TransportError("writer of '" + name + "': creation failed" +
                           (participant.enclave().empty()
                                ? std::string()
                                : " (DDS-Security: enclave '" + participant.enclave() +
                                      "' may not publish it?)"));
    }
  }
  ~Writer() override { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// False when Fast DDS did not accept the sample (history full past max_blocking_time, or the
  /// sample does not serialise).
  bool write(const Sample& sample) { return writer_->write(const_cast<Sample*>(&sample)); }
  bool write(const Sample& sample, eprosima::fastrtps::rtps::WriteParams& params) {
    return writer_->write(const_cast<Sample*>(&sample), params);
  }

  const MatchedPeers& matched() const { return matched_; }
  const Guid& guid() const { return writer_->guid(); }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.update(status.last_subscription_handle, status.current_count_change);
    if (on_matched_ && status.current_count_change > 0) {
      on_matched_(eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle));
    }
  }

  Participant& participant_;
  std::function<void(const Guid&)> on_matched_;
  MatchedPeers matched_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A DataReader of one topic and type. With a callback, every valid sample is handed to it on
/// the Fast DDS listener thread (one at a time: the reader's own mutex serialises them); without
/// one, take() polls.
template <class PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Sample = typename PubSubType::type;
  /// The sample may be moved from; info carries sample_identity and related_sample_identity.
  using Callback = std::function<void(Sample& sample, const eprosima::fastdds::dds::SampleInfo& info)>;

  /// Throws TransportError when Fast DDS refuses the reader.
  Reader(Participant& participant, std::string_view topic_name, const TopicQos& topic_qos,
         Callback on_sample = {})
      : participant_(participant), on_sample_(std::move(on_sample)) {
    const std::string name(topic_name);
    auto* topic = participant.topic(name, new CheckedType<PubSubType>());
    auto mask = eprosima::fastdds::dds::StatusMask::subscription_matched();
    mask << eprosima::fastdds::dds::StatusMask::liveliness_changed();
    if (on_sample_) mask << eprosima::fastdds::dds::StatusMask::data_available();
    reader_ = participant.subscriber()->create_datareader(topic, ReaderQos(topic_qos), this, mask);
    if (reader_ == nullptr) {
      throw TransportError("reader of '" + name + "': creation failed" +
                           (participant.enclave().empty()
                                ? std::string()
                                : " (DDS-Security: enclave '" + participant.enclave() +
                                      "' may not subscribe to it?)"));
    }
  }
  ~Reader() override { participant_.subscriber()->delete_datareader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// The next valid sample, if any (only for readers without a callback).
  bool take(Sample& sample, eprosima::fastdds::dds::SampleInfo& info) {
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }

  const MatchedPeers& matched() const { return matched_; }
  /// The matched writers' liveliness (meaningful on topics with a liveliness lease).
  const WriterLiveliness& liveliness() const { return liveliness_; }
  const Guid& guid() const { return reader_->guid(); }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    liveliness_.update(status);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    std::lock_guard lock(callback_mutex_);
    while (reader->take_next_sample(&sample_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (info_.valid_data) on_sample_(sample_, info_);
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.update(status.last_publication_handle, status.current_count_change);
  }

  Participant& participant_;
  Callback on_sample_;
  MatchedPeers matched_;
  WriterLiveliness liveliness_;
  std::mutex callback_mutex_;
  Sample sample_;  // reused: deserialising into it keeps its strings' and vectors' capacity
  eprosima::fastdds::dds::SampleInfo info_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace dockplan::transport
