#pragma once
// Request/reply over two topics, as ROS 2 services map onto DDS (rq/<name>Request,
// rr/<name>Reply). Replies are correlated by the id in the payload (RequestId: client id +
// sequence), so a client of any DDS vendor can use the service; the server also sets
// related_sample_identity = (requester's reply-reader GUID, request sequence number) as
// rmw_fastrtps does, so ROS 2 clients match replies their way.
//
// First reply to another vendor's client. A reliable, volatile reader of Cyclone DDS
// (and others that follow the same reading of the RTPS spec) decides where its history of a
// newly matched writer ends and live data begins from the first HEARTBEAT it processes: every
// sequence number up to that heartbeat's last one counts as old history, is acknowledged and never
// delivered. Fast DDS 2.9 sends one heartbeat when it matches a reader and none later while it has
// nothing unacknowledged; it answers a client's pre-emptive ACKNACK with a heartbeat only for the
// base-0 form Fast DDS itself sends (Cyclone's has base 1). Discovery is asymmetric, so that one
// heartbeat often reaches the client before the client has discovered our reply writer and is
// dropped; the first heartbeat the client then processes is the one piggybacked on our reply,
// which covers the reply, and the reply is lost although both sides were matched. The fix, at the
// root: before the first reply to a reader that did not identify itself (no
// related_sample_identity, i.e. not Fast DDS or rmw_fastrtps), the reply is held until our writer
// has matched that reader (found by the requester's participant, the GUID prefix of its request
// writer), and then the reply writer sends a heartbeat of its own (assert_liveliness() on a
// MANUAL_BY_TOPIC writer, qos::kServiceReply) before it writes the reply. That heartbeat's last
// sequence number is below the reply's, and it is sent after the client discovered the writer (a
// client sends only once both its endpoints are matched), so the client starts its live data
// before the reply. Heartbeat and reply leave on one socket in that order. Later replies to the
// same reader need nothing: once a client has processed a heartbeat, it is in sync.
//
// A Service trait names the types and topics:
//   struct S { using RequestType = …PubSubType; using ReplyType = …PubSubType;
//              static constexpr std::string_view kRequestTopic, kReplyTopic;
//              static void set_internal_error(Reply&, const std::string& message); };
// Request and Reply both have an id() of type dockplan::msg::RequestId.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dockplan/transport/topic.hpp"

namespace dockplan::transport {

/// Settings of ServiceServer; defaults in brackets.
struct ServiceServerOptions {
  /// How long a reply waits for the requester's reply reader to match (the service race of
  /// Fast DDS 2.9: the request can arrive before discovery has matched our reply writer
  /// to the requester's reader, and a volatile reader never gets a reply written before it
  /// matched), s [10]. The reply is held, not the service: it goes out when the reader matches;
  /// past the wait it is dropped and counted in unmatched_replies().
  double reply_match_wait_s = 10.0;
};

/// Answers requests with a handler that runs on the Fast DDS listener thread, one at a time. A
/// handler that would take long (an on-demand solve) defers: it keeps the request's ReplyTo and
/// returns, so the listener thread goes on serving other requests, and the reply is sent later,
/// from any thread, with reply().
template <class Service>
class ServiceServer {
 public:
  using Request = typename Service::RequestType::type;
  using Reply = typename Service::ReplyType::type;
  /// Fills reply (already reset to defaults except for what the previous call left: the handler
  /// sets every field it answers). An exception becomes Service::set_internal_error.
  using Handler = std::function<void(const Request& request, Reply& reply)>;

  /// Where the reply to one request goes: its id and its requester. Cheap to copy.
  struct ReplyTo {
    std::decay_t<decltype(std::declval<const Request&>().id())> id;
    Guid requester_reader;  ///< the requester's reply reader, unknown for other vendors' clients
    Guid requester_writer;  ///< the requester's request writer (its prefix names its participant)
    eprosima::fastrtps::rtps::WriteParams params;
  };
  /// Either fills reply and returns true (sent at once), or keeps `to` and returns false, and
  /// then calls reply(to, …) exactly once, later, from any thread. An exception becomes
  /// Service::set_internal_error, sent at once.
  using DeferringHandler = std::function<bool(const Request& request, Reply& reply, const ReplyTo& to)>;

  ServiceServer(Participant& participant, Handler handler, const ServiceServerOptions& options = {})
      : ServiceServer(participant,
                      DeferringHandler([handler = std::move(handler)](const Request& request, Reply& reply,
                                                                      const ReplyTo&) {
                        handler(request, reply);
                        return true;
                      }),
                      options) {}

  ServiceServer(Participant& participant, DeferringHandler handler, const ServiceServerOptions& options = {})
      : options_(options),
        handler_(std::move(handler)),
        replies_(participant, Service::kReplyTopic, qos::kServiceReply,
                 [this](const Guid& reader) { flush_held(reader); }),
        requests_(participant, Service::kRequestTopic, qos::kService,
                  [this](Request& request, const eprosima::fastdds::dds::SampleInfo& info) {
                    answer(request, info);
                  }) {}

  /// Sends a deferred reply (its id is set from `to`). Thread-safe; the server must still exist.
  void reply(const ReplyTo& to, Reply& reply) {
    reply.id(to.id);
    send(to, reply);
  }

  /// Requests answered so far (deferred ones when their reply is sent).
  std::uint64_t served() const { return served_.load(); }
  /// Requests whose handler deferred the reply.
  std::uint64_t deferred() const { return deferred_.load(); }
  /// Replies dropped because the requester's reply reader did not match in time.
  std::uint64_t unmatched_replies() const { return unmatched_.load(); }
  /// Replies Fast DDS refused to write.
  std::uint64_t failed_writes() const { return failed_writes_.load(); }
  /// Heartbeats before a first reply to another vendor's reader that Fast DDS refused to send
  /// (assert_liveliness failed): that reply may have been taken for old history.
  std::uint64_t failed_heartbeats() const { return failed_heartbeats_.load(); }
  const MatchedPeers& requesters() const { return requests_.matched(); }

 private:
  void answer(const Request& request, const eprosima::fastdds::dds::SampleInfo& info) {
    using namespace eprosima::fastrtps::rtps;
    // ROS 2 (and our) clients put their reply reader's GUID here; other clients leave it unknown.
    ReplyTo to;
    to.id = request.id();
    to.requester_reader = info.related_sample_identity.writer_guid();
    to.requester_writer = info.sample_identity.writer_guid();
    const Guid reply_reader = to.requester_reader != GUID_t::unknown()
                                  ? to.requester_reader
                                  : info.sample_identity.writer_guid();
    to.params.related_sample_identity(
        SampleIdentity().writer_guid(reply_reader).sequence_number(info.sample_identity.sequence_number()));
    reply_ = Reply();
    bool now = true;
    try {
      now = handler_(request, reply_, to);
    } catch (const std::exception& e) {
      reply_ = Reply();
      Service::set_internal_error(reply_, e.what());
      now = true;
    }
    if (!now) {
      ++deferred_;
      return;
    }
    reply_.id(request.id());
    send(to, reply_);
  }

  void send(const ReplyTo& to, const Reply& reply) {
    using namespace eprosima::fastrtps::rtps;
    ++served_;  // before the write: a client that has its reply sees it counted
    const bool identified = to.requester_reader != GUID_t::unknown();
    Guid reader = to.requester_reader;
    {
      std::lock_guard lock(held_mutex_);
      drop_expired();
      // Another vendor's client names no reader: its reply reader is the one of the requester's
      // participant. Until our writer has matched it, a reply would not reach it at all.
      if (!identified) reader = replies_.matched().of_participant(to.requester_writer.guidPrefix);
      if (reader == GUID_t::unknown() || !replies_.matched().contains(reader)) {
        held_.push_back({reader, to.requester_writer.guidPrefix, reply, to.params, !identified,
                         std::chrono::steady_clock::now() + wait()});
        return;
      }
    }
    write(reader, reply, to.params, !identified);
  }

  // Writes one reply to a matched reader; the first one to a reader that did not identify itself
  // goes after a heartbeat (see the top of this file).
  void write(const Guid& reader, const Reply& reply, eprosima::fastrtps::rtps::WriteParams params,
             bool foreign) {
    std::lock_guard lock(write_mutex_);  // the heartbeat and the reply, in this order
    if (foreign && std::find(synced_.begin(), synced_.end(), reader) == synced_.end()) {
      // Readers that went away are forgotten here, so the list stays as long as the matched set.
      std::erase_if(synced_, [&](const Guid& g) { return !replies_.matched().contains(g); });
      if (replies_.get()->assert_liveliness() == ReturnCode_t::RETCODE_OK) {
        synced_.push_back(reader);
      } else {
        ++failed_heartbeats_;
      }
    }
    if (!replies_.write(reply, params)) ++failed_writes_;
  }

  std::chrono::steady_clock::duration wait() const {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options_.reply_match_wait_s));
  }

  void drop_expired() {
    const auto now = std::chrono::steady_clock::now();
    const auto expired = std::remove_if(held_.begin(), held_.end(),
                                        [&](const Held& h) { return h.deadline < now; });
    unmatched_ += static_cast<std::uint64_t>(held_.end() - expired);
    held_.erase(expired, held_.end());
  }

  // Called when a reader matches the reply writer: send it the replies held for it (named by
  // GUID, or by participant for another vendor's client).
  void flush_held(const Guid& reader) {
    std::vector<Held> ready;
    {
      std::lock_guard lock(held_mutex_);
      drop_expired();
      for (auto it = held_.begin(); it != held_.end();) {
        const bool for_it = it->reader == reader ||
                            (it->reader == Guid::unknown() && it->participant == reader.guidPrefix);
        if (for_it) {
          ready.push_back(std::move(*it));
          it = held_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (Held& h : ready) write(reader, h.reply, h.params, h.foreign);
  }

  struct Held {
    Guid reader;  ///< unknown while another vendor's reader is not matched yet
    eprosima::fastrtps::rtps::GuidPrefix_t participant;  ///< the requester's
    Reply reply;
    eprosima::fastrtps::rtps::WriteParams params;
    bool foreign;  ///< the requester did not name its reader
    std::chrono::steady_clock::time_point deadline;
  };

  ServiceServerOptions options_;
  DeferringHandler handler_;
  Reply reply_;  // the listener thread's; deferred replies bring their own
  std::mutex held_mutex_;
  std::vector<Held> held_;  // replies waiting for their requester's reader to match
  std::mutex write_mutex_;
  std::vector<Guid> synced_;  // unnamed readers that were sent a heartbeat before their first reply
  std::atomic<std::uint64_t> failed_heartbeats_{0};
  std::atomic<std::uint64_t> served_{0};
  std::atomic<std::uint64_t> deferred_{0};
  std::atomic<std::uint64_t> unmatched_{0};
  std::atomic<std::uint64_t> failed_writes_{0};
  Writer<typename Service::ReplyType> replies_;    // before requests_: answer() uses it
  Reader<typename Service::RequestType> requests_;  // destroyed first: no answer() after it
};

/// What a ServiceClient::call() came to.
enum class CallStatus {
  kOk,           ///< the reply with this request's id arrived
  kNoService,    ///< no server matched both endpoints before the timeout; nothing was sent
  kTimeout,      ///< sent, but no reply before the timeout
  kWriteFailed,  ///< Fast DDS refused the request sample
};
const char* to_string(CallStatus status);

template <class Service>
class ServiceClient;

/// The one reply reader of a service in a participant, shared by all its ServiceClients there: a
/// reply is received and decoded once and handed to the client whose id it carries, instead of
/// reaching (and being decoded by) one reader per client. Replies for ids not registered here are
/// other participants' and are dropped.
template <class Service>
class ReplyRouter {
 public:
  using Reply = typename Service::ReplyType::type;

  explicit ReplyRouter(Participant& participant)
      : reader_(participant, Service::kReplyTopic, qos::kServiceReply,
                [this](Reply& reply, const eprosima::fastdds::dds::SampleInfo&) { route(reply); }) {}

  /// Throws TransportError when another client of this participant has the id.
  void add(std::uint64_t client_id, ServiceClient<Service>* client) {
    const std::lock_guard lock(mutex_);
    if (!clients_.emplace(client_id, client).second) {
      throw TransportError("client id " + std::to_string(client_id) + " of '" + std::string(Service::kReplyTopic) +
                           "' is already taken by another client of this participant");
    }
  }
  /// After it returns, the client gets no more replies.
  void remove(std::uint64_t client_id) {
    const std::lock_guard lock(mutex_);
    clients_.erase(client_id);
  }
  const Reader<typename Service::ReplyType>& reader() const { return reader_; }

 private:
  void route(Reply& reply) {
    const std::lock_guard lock(mutex_);  // held while the client takes it: remove() waits for that
    const auto it = clients_.find(reply.id().client_id());
    if (it != clients_.end()) it->second->receive(reply);
  }

  std::mutex mutex_;
  std::unordered_map<std::uint64_t, ServiceClient<Service>*> clients_;
  Reader<typename Service::ReplyType> reader_;  // last: destroyed first, no route() after it
};

/// Sends requests and waits for their replies. call() is thread-safe: several threads may have
/// requests outstanding on one client. The clients of a service in one participant share one
/// reply reader (ReplyRouter).
template <class Service>
class ServiceClient {
 public:
  using Request = typename Service::RequestType::type;
  using Reply = typename Service::ReplyType::type;

  /// client_id 0 picks a random nonzero id. Throws TransportError when another client of this
  /// service in the participant has the id.
  explicit ServiceClient(Participant& participant, std::uint64_t client_id = 0)
      : client_id_(client_id != 0 ? client_id : random_id()),
        requests_(participant, Service::kRequestTopic, qos::kService),
        router_(participant.shared<ReplyRouter<Service>>(std::string(Service::kReplyTopic), [&] {
          return std::make_shared<ReplyRouter<Service>>(participant);
        })) {
    outstanding_.reserve(16);
    router_->add(client_id_, this);
  }
  ~ServiceClient() { router_->remove(client_id_); }
  ServiceClient(const ServiceClient&) = delete;
  ServiceClient& operator=(const ServiceClient&) = delete;

  /// True once a server matched both the request writer and the reply reader.
  bool wait_for_service(std::chrono::steady_clock::time_point deadline) const {
    return requests_.matched().wait_for_count(1, deadline) &&
           router_->reader().matched().wait_for_count(1, deadline);
  }
  bool wait_for_service(std::chrono::nanoseconds timeout) const {
    return wait_for_service(std::chrono::steady_clock::now() + timeout);
  }

  /// Sets request.id() (this client's id, next sequence), sends it once and waits for its reply
  /// until timeout (which includes waiting for a server to match).
  CallStatus call(Request& request, Reply& reply, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!wait_for_service(deadline)) return CallStatus::kNoService;
    Outstanding slot;
    slot.reply = &reply;
    {
      std::lock_guard lock(mutex_);
      slot.sequence = ++last_sequence_;
      outstanding_.push_back(&slot);
    }
    request.id().client_id(client_id_);
    request.id().sequence_number(slot.sequence);
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity().writer_guid(router_->reader().guid());
    const bool written = requests_.write(request, params);
    std::unique_lock lock(mutex_);
    if (written) slot.arrived.wait_until(lock, deadline, [&] { return slot.done; });
    outstanding_.erase(std::find(outstanding_.begin(), outstanding_.end(), &slot));
    if (!written) return CallStatus::kWriteFailed;
    return slot.done ? CallStatus::kOk : CallStatus::kTimeout;
  }

  std::uint64_t client_id() const { return client_id_; }
  /// Replies with this client's id that matched no outstanding request (late after a timeout, or
  /// duplicates). Stays 0 when every reply is answered exactly once in time.
  std::uint64_t stray_replies() const { return stray_.load(); }
  const MatchedPeers& request_matches() const { return requests_.matched(); }
  const MatchedPeers& reply_matches() const { return router_->reader().matched(); }

 private:
  // One per call() in flight, on its caller's stack. Each has its own condition variable, so a
  // reply wakes only the thread that waits for it, not every caller of a shared client.
  struct Outstanding {
    Reply* reply = nullptr;
    std::uint64_t sequence = 0;
    bool done = false;
    std::condition_variable arrived;
  };

  static std::uint64_t random_id() {
    std::random_device device;
    std::uint64_t id = 0;
    while (id == 0) id = (std::uint64_t{device()} << 32) ^ device();
    return id;
  }

  friend class ReplyRouter<Service>;
  void receive(Reply& reply) {  // a reply with this client's id
    std::lock_guard lock(mutex_);
    const auto it = std::find_if(outstanding_.begin(), outstanding_.end(), [&](Outstanding* o) {
      return o->sequence == reply.id().sequence_number();
    });
    if (it == outstanding_.end() || (*it)->done) {
      ++stray_;
      return;
    }
    std::swap(*(*it)->reply, reply);
    (*it)->done = true;
    // Notified under the lock: once it is released the caller may return and destroy the slot.
    (*it)->arrived.notify_one();
  }

  const std::uint64_t client_id_;
  std::mutex mutex_;
  std::vector<Outstanding*> outstanding_;
  std::uint64_t last_sequence_ = 0;
  std::atomic<std::uint64_t> stray_{0};
  Writer<typename Service::RequestType> requests_;
  std::shared_ptr<ReplyRouter<Service>> router_;  // the destructor stops receive() first
};

}  // namespace dockplan::transport
