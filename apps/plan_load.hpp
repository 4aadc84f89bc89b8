#pragma once
// `dockplan plan-bench --clients N --seconds S`: a plan service under load. N clients (threads,
// one participant) ask as fast as their replies come for S seconds; every reply is checked against
// its request (id, and the grid path of the client's own offset), so a lost or crossed reply is
// counted, not just slow. Optionally the service's RSS is sampled (/proc/PID/status) and the
// setpoint stream of a docking controller running beside it is timed.

#include <sys/types.h>

#include <chrono>
#include <string>

#include "dockplan/transport/participant.hpp"

namespace dockplan::apps {

struct PlanLoadOptions {
  int clients = 16;                ///< concurrent clients (threads), [1, 64]
  /// false: one PlanClient per client thread; true: the threads share one PlanClient (call() is
  /// thread-safe; replies matched by sequence number). Either way the clients of the one
  /// participant share one reply reader.
  bool shared_client = false;
  double seconds = 60.0;           ///< measuring time, s, (0, 3600]
  double timeout_s = 1.0;          ///< per request; a reply later than this is lost
  pid_t service_pid = 0;           ///< sample this process's RSS every second; 0: none
  double setpoint_rate_hz = 0.0;   ///< time rt/dockplan/joint_setpoint against this rate; 0: off
  /// SCHED_FIFO priority, [0, 99], of the setpoint reader's participant threads (they inherit it
  /// from the thread that creates them), as a real-time bridge would run its receiver; 0: the
  /// default scheduler. Needs root or CAP_SYS_NICE; refused with a message otherwise.
  int monitor_priority = 0;
  /// Where the setpoint reader runs: false (the default) in a child process of its own, started
  /// as `<this program's command line> --as-setpoint-monitor`; true: this process is that child.
  /// A process of its own, as a bridge is: with DDS-Security, OpenSSL 3.0 takes one process-wide
  /// lock on every secured sample received, and SCHED_FIFO receive threads contending for it with
  /// the client threads' (which cannot run while the FIFO threads spin for it on both cores)
  /// stalled the whole machine until the kernel's real-time throttling (0.95 s of every second).
  bool as_setpoint_monitor = false;
  transport::ParticipantOptions dds;  ///< security_dir unresolved: clients take "operator", the setpoint reader "bridge"
  std::string where;               ///< what the output says about the DDS setup
  bool json = false;
};

/// Runs the load and prints its figures; 0 when no reply was lost or crossed, 1 otherwise.
/// Throws std::invalid_argument naming the option for a bad value.
int RunPlanLoad(const PlanLoadOptions& options);

/// Waits up to `grace` for child `pid` to exit, then SIGKILLs it; either way it is reaped.
void ReapChild(pid_t pid, std::chrono::milliseconds grace);

/// The setpoint monitor child's side of RunPlanLoad (options.as_setpoint_monitor): reads
/// rt/dockplan/joint_setpoint and answers its parent on stdin/stdout; 0 when done.
int RunSetpointMonitor(const PlanLoadOptions& options);

}  // namespace dockplan::apps
