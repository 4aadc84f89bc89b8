#pragma once
// A loopback device that keeps every command it was sent, so a test can prove what reached it.

#include <vector>

#include "dockplan/hardware/loopback_device.hpp"

namespace dockplan::testing {

class RecordingDevice : public hardware::LoopbackDevice {
 public:
  using LoopbackDevice::LoopbackDevice;
  struct Write {
    double time_s;
    std::vector<double> position, velocity;
  };
  std::vector<Write> written;

 protected:
  hardware::Result on_write(double time_s, double period_s) override {
    written.push_back({time_s, position_command(), velocity_command()});
    return LoopbackDevice::on_write(time_s, period_s);
  }
};

}  // namespace dockplan::testing
