#pragma once
// A DDS domain of its own for each test process: CTest runs test processes in parallel on one
// loopback, and two services on one domain would both answer. A domain is claimed with an
// exclusive flock on /tmp/dockplan-dds-domain-<N>.lock, held until the process exits (the kernel
// drops it even when the process is killed, so nothing stale remains to clean). Claims are even
// domains and each reserves the odd one above it too: `plan-bench` puts its bare-Fast-DDS
// baseline service on --domain + 1, and a neighbour test must not find it there.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace dockplan::testing {

inline int claim_test_domain() {
  static const int domain = [] {
    for (int d = 100; d <= 230; d += 2) {
      const std::string path = "/tmp/dockplan-dds-domain-" + std::to_string(d) + ".lock";
      const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the claim lasts
      ::close(fd);
    }
    throw std::runtime_error("no free DDS test domain pair in [100, 231]");
  }();
  return domain;
}

}  // namespace dockplan::testing
