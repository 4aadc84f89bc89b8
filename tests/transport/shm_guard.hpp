#pragma once
// Checks that a test leaves nothing of the project's in /dev/shm. While it lives it samples the
// Fast DDS segments this process maps (and those the test's children noted, via watch()); check()
// fails for any of them still present. Port segments (fastrtps_port*, shared by every participant
// on a port) that appeared during the test and that no process maps any more are removed first:
// Fast DDS 2.9 leaves one behind when its listener stops while another process still sends to it,
// and a killed process cannot remove its own.

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "child_process.hpp"

namespace dockplan::testing {

class ShmGuard {
 public:
  ShmGuard() : ports_before_(port_names()), sampler_([this] { sample_loop(); }) {}
  ~ShmGuard() { stop(); }
  ShmGuard(const ShmGuard&) = delete;
  ShmGuard& operator=(const ShmGuard&) = delete;

  /// Adds the segments a child created (call after Child::note_segments(), before it is gone).
  void watch(const Child& child) {
    std::lock_guard lock(mutex_);
    for (const auto& s : child.noted_segments()) seen_.insert(s);
  }
  /// Records this process's segments now (the sampler does so every 100 ms as well).
  void sample() {
    const auto now = Child::segments_of("self");
    std::lock_guard lock(mutex_);
    seen_.insert(now.begin(), now.end());
  }
  /// Call when every participant and child of the test is gone: a failure for each segment left.
  void check() {
    stop();
    remove_orphan_ports();
    std::lock_guard lock(mutex_);
    for (const auto& path : seen_) {
      EXPECT_FALSE(std::filesystem::exists(path)) << path << " is left in /dev/shm";
      std::filesystem::remove(path);  // the next test starts clean either way
    }
  }
  std::size_t seen() {
    std::lock_guard lock(mutex_);
    return seen_.size();
  }

 private:
  void stop() {
    if (sampler_.joinable()) {
      stop_ = true;
      sampler_.join();
    }
  }
  void sample_loop() {
    while (!stop_) {
      sample();
      for (int i = 0; i < 10 && !stop_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  static std::set<std::string> port_names() {
    std::set<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
      const std::string name = entry.path().filename().string();
      if (name.find("fastrtps_port") != std::string::npos) out.insert(name);
    }
    return out;
  }
  static std::set<std::string> mapped() {
    std::set<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      const std::string pid = entry.path().filename().string();
      if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream maps(entry.path() / "maps");
      for (std::string line; std::getline(maps, line);) {
        const auto at = line.find("/dev/shm/");
        if (at != std::string::npos) out.insert(line.substr(at + 9));
      }
    }
    return out;
  }
  void remove_orphan_ports() {
    const std::set<std::string> in_use = mapped();
    for (const auto& name : port_names()) {
      std::string port = name;
      if (port.rfind("sem.", 0) == 0) port = port.substr(4);
      for (const char* suffix : {"_mutex", "_el"}) {
        if (port.size() > std::strlen(suffix) && port.ends_with(suffix)) port.resize(port.size() - std::strlen(suffix));
      }
      if (ports_before_.count(name) != 0 || in_use.count(port) != 0) continue;
      std::filesystem::remove(std::filesystem::path("/dev/shm") / name);
    }
  }

  std::set<std::string> ports_before_;
  std::mutex mutex_;
  std::set<std::string> seen_;
  std::atomic<bool> stop_{false};
  std::thread sampler_;
};

}  // namespace dockplan::testing
