#include "dockplan/transport/plan_service.hpp"

#include <chrono>

#include "dockplan/transport/plan_conversions.hpp"
#include "dockplan/transport/stamp.hpp"

namespace dockplan::transport {

void PlanService::set_internal_error(msg::PlanReply& reply, const std::string& message) {
  reply.status(msg::PlanReply_Constants::INTERNAL_ERROR);
  reply.message(message);
}

void PlanServer::Answer(const planner::PlanLookup& lookup, const msg::PlanRequest& request,
                        msg::PlanReply* reply) {
  planner::PlanQuery query;
  const std::string error = ToPlanQuery(request, &query);
  if (!error.empty()) {
    planner::PlanAnswer answer;
    answer.status = planner::PlanStatus::kBadRequest;
    answer.message = error;
    ToPlanReply(answer, reply);
    return;
  }
  ToPlanReply(lookup.answer(query), reply);
}

PlanServer::PlanServer(Participant& participant, const planner::PlanLookup& lookup,
                       const ServiceServerOptions& options)
    : PlanServer(participant, nullptr, lookup, options) {}

PlanServer::PlanServer(Participant& participant, std::unique_ptr<planner::OnDemandPlanner> planner,
                       const ServiceServerOptions& options)
    : PlanServer(participant, std::move(planner),
                 planner ? planner->study_lookup()
                         : throw TransportError("PlanServer: the on-demand planner is null"),
                 options) {}

PlanServer::PlanServer(Participant& participant, std::unique_ptr<planner::OnDemandPlanner>&& planner,
                       const planner::PlanLookup& lookup, const ServiceServerOptions& options)
    : on_demand_(std::move(planner)),
      lookup_(lookup),
      status_(participant, topics::kDockingStatus, qos::kStatus),
      server_(participant,
              ServiceServer<PlanService>::DeferringHandler(
                  [this](const msg::PlanRequest& request, msg::PlanReply& reply, const ReplyTo& to) {
                    return handle(request, reply, to);
                  }),
              options) {
  if (!publish_status(msg::DockingStatus_Constants::IDLE, "serving plans")) {
    throw TransportError("docking status: the first sample was not written");
  }
}

bool PlanServer::handle(const msg::PlanRequest& request, msg::PlanReply& reply, const ReplyTo& to) {
  if (!on_demand_) {
    Answer(lookup_, request, &reply);
    return true;
  }
  planner::PlanQuery query;
  const std::string error = ToPlanQuery(request, &query);
  if (!error.empty()) {
    Answer(lookup_, request, &reply);  // the same BAD_REQUEST reply
    return true;
  }
  std::optional<planner::PlanAnswer> now = on_demand_->answer(query, [this, to](planner::PlanAnswer answer) {
    msg::PlanReply later;
    ToPlanReply(answer, &later);
    server_.reply(to, later);
  });
  if (!now) return false;
  ToPlanReply(*now, &reply);
  return true;
}

// The planner stops first (its callbacks write replies through server_), then server_ goes.
PlanServer::~PlanServer() {
  if (on_demand_) on_demand_->stop();
  publish_status(msg::DockingStatus_Constants::SHUTDOWN, "service stopping");
}

bool PlanServer::publish_status(std::uint8_t phase, const std::string& reason) {
  msg::DockingStatus status;
  status.stamp(ToStamp(WallClockSeconds()));
  status.phase(phase);
  status.reason(reason);
  status.model_sha256(lookup_.analysis().model_sha256);
  return status_.write(status);
}

PlanClient::PlanClient(Participant& participant, std::uint64_t client_id)
    : client_(participant, client_id) {}

PlanResult PlanClient::plan(const planner::PlanQuery& query, std::chrono::nanoseconds timeout) {
  msg::PlanRequest request;
  ToPlanRequest(query, &request);
  msg::PlanReply reply;
  PlanResult result;
  result.call = client_.call(request, reply, timeout);
  result.sequence = request.id().sequence_number();
  if (result.call == CallStatus::kOk) result.answer = ToPlanAnswer(reply);
  return result;
}

const char* to_string(CallStatus status) {
  switch (status) {
    case CallStatus::kOk: return "ok";
    case CallStatus::kNoService: return "no service matched";
    case CallStatus::kTimeout: return "no reply before the timeout";
    case CallStatus::kWriteFailed: return "the request could not be written";
  }
  return "unknown";
}

}  // namespace dockplan::transport
