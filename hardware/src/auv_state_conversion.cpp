#include "dockplan/hardware/auv_state_conversion.hpp"

#include "dockplan/transport/stamp.hpp"

namespace dockplan::hardware {

void ToAuvState(const VehicleFix& fix, double stamp_offset_s, msg::AuvState* out) {
  out->stamp(transport::ToStamp(fix.measured_s + stamp_offset_s));
  out->pose().position().x(fix.position_m.x());
  out->pose().position().y(fix.position_m.y());
  out->pose().position().z(fix.position_m.z());
  out->pose().orientation().x(fix.orientation.x());
  out->pose().orientation().y(fix.orientation.y());
  out->pose().orientation().z(fix.orientation.z());
  out->pose().orientation().w(fix.orientation.w());
  const Eigen::Vector3d v = fix.velocity_mps.value_or(Eigen::Vector3d::Zero());
  out->velocity().linear().x(v.x());
  out->velocity().linear().y(v.y());
  out->velocity().linear().z(v.z());
  out->velocity().angular().x(0.0);
  out->velocity().angular().y(0.0);
  out->velocity().angular().z(0.0);
  for (std::size_t i = 0; i < 36; ++i) out->covariance()[i] = fix.covariance[i];
  out->source(fix.source);
  out->has_velocity(fix.velocity_mps.has_value());
}

}  // namespace dockplan::hardware
