#pragma once
// The plan service over DDS (rq/dockplan/planRequest, rr/dockplan/planReply): PlanServer answers
// from a PlanLookup and publishes the docking status; PlanClient is what other programs use.

#include <chrono>
#include <cstdint>
#include <string>

#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/PlanReply.h"
#include "dockplan/msg/PlanReplyPubSubTypes.h"
#include "dockplan/msg/PlanRequest.h"
#include "dockplan/msg/PlanRequestPubSubTypes.h"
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

/// Answers plan requests from lookup (which must outlive the server) and publishes
/// rt/dockplan/docking_status: IDLE when it starts serving, SHUTDOWN when destroyed.
/// A malformed request gets a BAD_REQUEST reply naming the field; the server keeps serving.
class PlanServer {
 public:
  PlanServer(Participant& participant, const planner::PlanLookup& lookup,
             const ServiceServerOptions& options = {});
  ~PlanServer();

  /// Publishes a docking status (phase: msg::DockingStatus_Constants) with this reason.
  bool publish_status(std::uint8_t phase, const std::string& reason);

  const ServiceServer<PlanService>& service() const { return server_; }

  /// The reply a request gets, without DDS: what the handler does. Exposed for tests and for
  /// the benchmark's bare round trip.
  static void Answer(const planner::PlanLookup& lookup, const msg::PlanRequest& request,
                     msg::PlanReply* reply);

 private:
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
