#pragma once
// The acoustic sensor's DDS edge: a VehicleFix as rt/dockplan/auv_state carries it.

#include "dockplan/hardware/acoustic_sensor.hpp"
#include "dockplan/msg/AuvState.h"

namespace dockplan::hardware {

/// Fills out from fix: stamp = measured_s + stamp_offset_s (the time the fix is valid at, not when
/// it arrived), pose, covariance and source; velocity is the fix's (dvl-ins) or zero for a USBL,
/// which measures none (source "usbl" says so).
void ToAuvState(const VehicleFix& fix, double stamp_offset_s, msg::AuvState* out);

}  // namespace dockplan::hardware
