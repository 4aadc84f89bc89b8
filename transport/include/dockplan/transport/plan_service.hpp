#pragma once
// The plan service over DDS (rq/dockplan/planRequest, rr/dockplan/planReply): PlanServer answers
// from a PlanLookup and publishes the docking status; PlanClient is what other programs use.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/PlanReply.h"
#include "dockplan/msg/PlanReplyPubSubTypes.h"
#include "dockplan/msg/PlanRequest.h"
#include "dockplan/msg/PlanRequestPubSubTypes.h"
#include "dockplan/planner/on_demand_planner.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/transport/service.hpp"

namespace dockplan::transport {

/// The Service trait of the plan service (see service.hpp).
struct PlanService {
  using RequestType = msg::PlanRequestPubSubType;
  using ReplyType = msg::PlanReplyPubSubType;
  static constexpr std::string_view kRequestTopic = topics::kPlanRequest;
  static constexpr std::string_view kReplyTopic = topics::kPlanReply;
  static void set_internal_error(msg::PlanReply& reply, const std::string& message);
};

/// Answers plan requests and publishes rt/dockplan/docking_status: IDLE when it starts serving,
/// SHUTDOWN when destroyed. The status writer has AUTOMATIC liveliness with a 2 s lease
/// (qos::kStatus): a reader of the status sees the service alive while its process runs and
/// not alive within 2 s of the process dying or losing the network.
/// A malformed request gets a BAD_REQUEST reply naming the field; the server keeps serving.
class PlanServer {
 public:
  /// Answers from lookup alone (which must outlive the server): directions outside the study
  /// get OUTSIDE_STUDY.
  PlanServer(Participant& participant, const planner::PlanLookup& lookup,
             const ServiceServerOptions& options = {});
  /// Answers from planner, which solves directions outside the study on demand on its own
  /// thread: the request waits (its reply is deferred), the service goes on answering others.
  /// The server owns the planner and stops it (cancelling a solve) before it stops serving.
  PlanServer(Participant& participant, std::unique_ptr<planner::OnDemandPlanner> planner,
             const ServiceServerOptions& options = {});
  ~PlanServer();

  /// Publishes a docking status (phase: msg::DockingStatus_Constants) with this reason.
  bool publish_status(std::uint8_t phase, const std::string& reason);
  /// The status writer, for the docking controller's node to publish on: one writer of the
  /// topic per process, so a late joiner gets exactly one current status.
  Writer<msg::DockingStatusPubSubType>& status_writer() { return status_; }

  const ServiceServer<PlanService>& service() const { return server_; }
  /// The on-demand planner, or null when answering from a lookup alone.
  const planner::OnDemandPlanner* on_demand() const { return on_demand_.get(); }

  /// The reply a request gets, without DDS, from a lookup: what the handler does without an
  /// on-demand planner. Exposed for tests and for the benchmark's bare round trip.
  static void Answer(const planner::PlanLookup& lookup, const msg::PlanRequest& request,
                     msg::PlanReply* reply);

 private:
  using ReplyTo = ServiceServer<PlanService>::ReplyTo;
  // Both public constructors end here; planner is taken by reference so that it is moved only
  // after lookup (which may point into it) has been computed.
  PlanServer(Participant& participant, std::unique_ptr<planner::OnDemandPlanner>&& planner,
             const planner::PlanLookup& lookup, const ServiceServerOptions& options);
  bool handle(const msg::PlanRequest& request, msg::PlanReply& reply, const ReplyTo& to);

  std::unique_ptr<planner::OnDemandPlanner> on_demand_;  // destroyed last: server_ calls it
  const planner::PlanLookup& lookup_;
  Writer<msg::DockingStatusPubSubType> status_;
  ServiceServer<PlanService> server_;
};

/// What PlanClient::plan() came to.
struct PlanResult {
  CallStatus call = CallStatus::kNoService;
  planner::PlanAnswer answer;  ///< meaningful when call == kOk
  std::uint64_t sequence = 0;  ///< the request's sequence number
};

/// A client of the plan service. Thread-safe.
class PlanClient {
 public:
  explicit PlanClient(Participant& participant, std::uint64_t client_id = 0);

  /// Waits for a service to match both endpoints.
  bool wait_for_service(std::chrono::nanoseconds timeout) const {
    return client_.wait_for_service(timeout);
  }
  /// Sends the query and waits up to timeout (which includes waiting for a service).
  PlanResult plan(const planner::PlanQuery& query, std::chrono::nanoseconds timeout);
  /// The same on messages, for programs that build them themselves (and for benchmarks).
  CallStatus call(msg::PlanRequest& request, msg::PlanReply& reply, std::chrono::nanoseconds timeout) {
    return client_.call(request, reply, timeout);
  }

  std::uint64_t client_id() const { return client_.client_id(); }
  std::uint64_t stray_replies() const { return client_.stray_replies(); }

 private:
  ServiceClient<PlanService> client_;
};

}  // namespace dockplan::transport
