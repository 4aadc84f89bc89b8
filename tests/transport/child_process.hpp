#pragma once
// A child process for tests that run the built `dockplan` (or any program) beside the test: spawned
// with posix_spawn, SIGKILLed at destruction if still running, and whatever Fast DDS shared-memory
// segments it created removed after a kill (a killed process cannot remove its own).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace dockplan::testing {

/// A child process, SIGKILLed at destruction if still running.
class Child {
 public:
  explicit Child(std::vector<std::string> args) : baseline_(segments_of("self")) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      if (segments_.empty()) note_segments();
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      remove_segments();
    }
  }
  pid_t pid() const { return pid_; }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) exited_ = true, status_ = status;
    return !exited_;
  }
  /// Sends sig and waits up to timeout; the exit status, or -1 when it did not exit.
  int stop(int sig, std::chrono::seconds timeout) {
    kill(pid_, sig);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exited_ ? status_ : -1;
  }
  /// The per-participant /dev/shm segments the process has mapped (shared port segments, which
  /// other live participants use too, excluded).
  std::set<std::string> participant_segments() const {
    return segments_of(std::to_string(pid_));
  }
  /// The same for any process ("self" for this one).
  static std::set<std::string> segments_of(const std::string& pid) {
    std::ifstream maps("/proc/" + pid + "/maps");
    std::set<std::string> out;
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at == std::string::npos) continue;
      const std::string path = line.substr(at);
      if (path.find("fastrtps_port") != std::string::npos) continue;
      out.insert(path);
      out.insert(path + "_el");
    }
    return out;
  }
  /// Remembers the segments now, to remove them after a kill.
  /// Remembers the segments it created, to remove them after a kill: those it maps that did not
  /// exist in this process before it started (it maps ours too, to read what we send).
  void note_segments() {
    for (const auto& path : participant_segments()) {
      if (baseline_.count(path) == 0) segments_.insert(path);
    }
  }
  const std::set<std::string>& noted_segments() const { return segments_; }
  void remove_segments() {
    for (const auto& path : segments_) std::filesystem::remove(path);
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
  std::set<std::string> baseline_;  // this process's segments before the child started
  std::set<std::string> segments_;
};

}  // namespace dockplan::testing
