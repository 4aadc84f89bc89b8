#pragma once
// How the long-running commands (serve, bridge, vehicle) stop on SIGINT/SIGTERM: the signals are
// blocked before any DDS thread exists, so those threads inherit the blocked mask and no handler
// ever runs inside Fast DDS; the main thread waits for them (sigwait) or polls (sigtimedwait).

#include <pthread.h>
#include <signal.h>

namespace dockplan::apps {

/// Blocks SIGINT and SIGTERM in the calling thread (call it first, on the main thread) and
/// returns the set to wait on.
inline sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

}  // namespace dockplan::apps
