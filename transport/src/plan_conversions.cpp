#include "dockplan/transport/plan_conversions.hpp"

#include <Eigen/Geometry>

namespace dockplan::transport {
namespace {

namespace request_constants = msg::PlanRequest_Constants;
namespace reply_constants = msg::PlanReply_Constants;

void to_wire(const std::optional<planner::OptimalPath>& path, msg::ApproachPathChoice* choice) {
  *choice = msg::ApproachPathChoice();
  choice->valid(path.has_value());
  if (!path) return;
  choice->u_m(path->u_m);
  choice->v_m(path->v_m);
  choice->radius_m(path->radius_m);
  choice->guaranteed_offset_m(path->guaranteed_offset_m);
  choice->centre_in_region(path->in_region);
}

std::optional<planner::OptimalPath> from_wire(const msg::ApproachPathChoice& choice) {
  if (!choice.valid()) return std::nullopt;
  return planner::OptimalPath{.u_m = choice.u_m(), .v_m = choice.v_m(),
                              .radius_m = choice.radius_m(),
                              .guaranteed_offset_m = choice.guaranteed_offset_m(),
                              .in_region = choice.centre_in_region()};
}

void to_wire(const Eigen::Isometry3d& X, geometry_msgs::msg::Pose* pose) {
  const Eigen::Quaterniond quaternion(X.linear());
  pose->position().x(X.translation().x());
  pose->position().y(X.translation().y());
  pose->position().z(X.translation().z());
  pose->orientation().x(quaternion.x());
  pose->orientation().y(quaternion.y());
  pose->orientation().z(quaternion.z());
  pose->orientation().w(quaternion.w());
}

Eigen::Isometry3d from_wire(const geometry_msgs::msg::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const auto& o = pose.orientation();
  X.linear() = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position().x(), pose.position().y(), pose.position().z());
  return X;
}

planner::PlanStatus FromWire(std::uint8_t status) {
  switch (status) {
    case reply_constants::OK: return planner::PlanStatus::kOk;
    case reply_constants::BAD_REQUEST: return planner::PlanStatus::kBadRequest;
    case reply_constants::OUTSIDE_STUDY: return planner::PlanStatus::kOutsideStudy;
    case reply_constants::NO_GUARANTEED_REGION: return planner::PlanStatus::kNoGuaranteedRegion;
    case reply_constants::BUSY: return planner::PlanStatus::kBusy;
    default: return planner::PlanStatus::kInternalError;
  }
}

}  // namespace

std::uint8_t ToWire(planner::PlanStatus status) {
  switch (status) {
    case planner::PlanStatus::kOk: return reply_constants::OK;
    case planner::PlanStatus::kBadRequest: return reply_constants::BAD_REQUEST;
    case planner::PlanStatus::kOutsideStudy: return reply_constants::OUTSIDE_STUDY;
    case planner::PlanStatus::kNoGuaranteedRegion: return reply_constants::NO_GUARANTEED_REGION;
    case planner::PlanStatus::kBusy: return reply_constants::BUSY;
    case planner::PlanStatus::kInternalError: break;
  }
  return reply_constants::INTERNAL_ERROR;
}

std::string ToPlanQuery(const msg::PlanRequest& request, planner::PlanQuery* query) {
  const auto& offset = request.offset_m();
  if (!offset.empty() && offset.size() != 2) {
    return "offset_m has " + std::to_string(offset.size()) +
           " values: must have 0 (offset unknown) or 2 (u, v)";
  }
  if (request.nominal_path() != request_constants::NOMINAL_INSCRIBED &&
      request.nominal_path() != request_constants::NOMINAL_MEC) {
    return "nominal_path = " + std::to_string(request.nominal_path()) +
           ": must be 0 (NOMINAL_INSCRIBED) or 1 (NOMINAL_MEC)";
  }
  query->heading_rad = request.heading_rad();
  query->pitch_rad = request.pitch_rad();
  query->offset_m.reset();
  if (offset.size() == 2) query->offset_m = Eigen::Vector2d(offset[0], offset[1]);
  query->nominal = request.nominal_path() == request_constants::NOMINAL_MEC
                       ? planner::NominalPath::kMec
                       : planner::NominalPath::kInscribed;
  return {};
}

void ToPlanRequest(const planner::PlanQuery& query, msg::PlanRequest* request) {
  request->heading_rad(query.heading_rad);
  request->pitch_rad(query.pitch_rad);
  request->offset_m().clear();
  if (query.offset_m) request->offset_m({query.offset_m->x(), query.offset_m->y()});
  request->nominal_path(query.nominal == planner::NominalPath::kMec
                            ? request_constants::NOMINAL_MEC
                            : request_constants::NOMINAL_INSCRIBED);
}

void ToPlanReply(const planner::PlanAnswer& answer, msg::PlanReply* reply) {
  reply->status(ToWire(answer.status));
  reply->message(answer.message);
  reply->heading_rad(answer.heading_rad);
  reply->pitch_rad(answer.pitch_rad);
  reply->direction_error_rad(answer.direction_error_rad);
  reply->solved_on_demand(answer.solved_on_demand);
  to_wire(answer.mec, &reply->optimal_mec());
  to_wire(answer.inscribed, &reply->optimal_inscribed());
  reply->has_docking_pose(answer.nominal.has_value());
  reply->joint_names(answer.joint_names);
  reply->q().clear();
  if (answer.nominal) {
    reply->nominal_u_m(answer.nominal->u_m);
    reply->nominal_v_m(answer.nominal->v_m);
    reply->q(answer.nominal->q);
    reply->s_m(answer.nominal->s_m);
    to_wire(answer.nominal->X_DT, &reply->tcp_pose());
  }
  reply->offset_given(answer.at_offset.has_value());
  if (answer.at_offset) {
    reply->offset_path_u_m(answer.at_offset->u_m);
    reply->offset_path_v_m(answer.at_offset->v_m);
    reply->offset_on_grid(answer.at_offset->on_grid);
    reply->metric_mps(answer.at_offset->metric_mps);
    reply->in_guaranteed_region(answer.at_offset->in_guaranteed_region);
  }
  reply->v_th_mps(answer.v_th_mps);
  reply->model_name(answer.model_name);
  reply->model_sha256(answer.model_sha256);
  reply->study_name(answer.study_name);
}

planner::PlanAnswer ToPlanAnswer(const msg::PlanReply& reply) {
  planner::PlanAnswer answer;
  answer.status = FromWire(reply.status());
  answer.message = reply.message();
  if (answer.status == planner::PlanStatus::kInternalError && reply.status() != reply_constants::INTERNAL_ERROR) {
    answer.message = "unknown reply status " + std::to_string(reply.status()) + ": " + answer.message;
  }
  answer.heading_rad = reply.heading_rad();
  answer.pitch_rad = reply.pitch_rad();
  answer.direction_error_rad = reply.direction_error_rad();
  answer.solved_on_demand = reply.solved_on_demand();
  answer.mec = from_wire(reply.optimal_mec());
  answer.inscribed = from_wire(reply.optimal_inscribed());
  if (reply.has_docking_pose()) {
    answer.nominal = planner::NominalDockingPose{.u_m = reply.nominal_u_m(), .v_m = reply.nominal_v_m(),
                                                 .q = reply.q(), .s_m = reply.s_m(),
                                                 .X_DT = from_wire(reply.tcp_pose())};
  }
  if (reply.offset_given()) {
    answer.at_offset = planner::OffsetAssessment{.u_m = reply.offset_path_u_m(),
                                                 .v_m = reply.offset_path_v_m(),
                                                 .on_grid = reply.offset_on_grid(),
                                                 .metric_mps = reply.metric_mps(),
                                                 .in_guaranteed_region = reply.in_guaranteed_region()};
  }
  answer.v_th_mps = reply.v_th_mps();
  answer.joint_names = reply.joint_names();
  answer.model_name = reply.model_name();
  answer.model_sha256 = reply.model_sha256();
  answer.study_name = reply.study_name();
  return answer;
}

}  // namespace dockplan::transport
