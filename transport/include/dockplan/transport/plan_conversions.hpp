#pragma once
// The one place plan messages (IDL) and planner types meet: validation of the wire fields that
// only the wire has (sequence sizes, enum bytes), and the field-by-field copies.

#include <string>

#include "dockplan/msg/PlanReply.h"
#include "dockplan/msg/PlanRequest.h"
#include "dockplan/planner/plan_lookup.hpp"

namespace dockplan::transport {

/// Request → query. Returns why the request is malformed (naming the field and the value) and
/// leaves query unspecified, or returns "" on success. Range checks of the angles are the
/// planner's (PlanLookup::validate); this checks what only the wire can get wrong.
std::string ToPlanQuery(const msg::PlanRequest& request, planner::PlanQuery* query);
/// Query → request (id untouched: the client sets it).
void ToPlanRequest(const planner::PlanQuery& query, msg::PlanRequest* request);

/// Answer → reply (id untouched: the server copies the request's).
void ToPlanReply(const planner::PlanAnswer& answer, msg::PlanReply* reply);
/// Reply → answer; an unknown status byte becomes kInternalError with a message saying so.
planner::PlanAnswer ToPlanAnswer(const msg::PlanReply& reply);

std::uint8_t ToWire(planner::PlanStatus status);

}  // namespace dockplan::transport
