// dockplan plan-bench --clients N --seconds S: see plan_load.hpp.

#include "plan_load.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "dockplan/transport/topic.hpp"
#include "latency_stats.hpp"

namespace dockplan::apps {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// VmRSS of a process, KiB; -1 when it cannot be read (the process is gone).
long rss_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

// Runs make() with the calling thread on SCHED_FIFO `priority` (0: as it is), so that the threads
// make() starts (a participant's receive and event threads) inherit it; the calling thread gets
// its own policy back afterwards.
template <class Make>
auto with_fifo_priority(int priority, Make&& make) {
  if (priority == 0) return make();
  int policy = 0;
  sched_param saved{};
  pthread_getschedparam(pthread_self(), &policy, &saved);
  sched_param fifo{};
  fifo.sched_priority = priority;
  if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &fifo); error != 0) {
    throw std::runtime_error("--monitor-priority = " + std::to_string(priority) + ": SCHED_FIFO refused (" +
                             std::strerror(error) + "); run as root or with CAP_SYS_NICE, or pass 0");
  }
  struct Restore {
    int policy;
    sched_param param;
    ~Restore() { pthread_setschedparam(pthread_self(), policy, &param); }
  } restore{policy, saved};
  return make();
}

// The setpoint monitor child (see PlanLoadOptions::as_setpoint_monitor). Line protocol: the
// child writes "matched" once its reader matched a setpoint writer; the parent writes "start" and
// later "stop"; the child answers "gaps G", "arrivals N" and N arrival times (s since "start").
class SetpointMonitorProcess {
 public:
  SetpointMonitorProcess() {
    std::vector<std::string> args = own_command_line();
    args.emplace_back("--as-setpoint-monitor");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int to_child[2], from_child[2];
    if (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0) {
      throw std::runtime_error("setpoint monitor: pipe: " + std::string(std::strerror(errno)));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
    const int error = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(to_child[0]);
    ::close(from_child[1]);
    to_ = to_child[1];
    from_ = from_child[0];
    if (error != 0) throw std::runtime_error("setpoint monitor: could not start it: " + std::string(std::strerror(error)));
  }
  ~SetpointMonitorProcess() {
    ::close(to_);  // the child sees end of input and exits
    ::close(from_);
    ReapChild(pid_, std::chrono::seconds(5));
  }
  SetpointMonitorProcess(const SetpointMonitorProcess&) = delete;
  SetpointMonitorProcess& operator=(const SetpointMonitorProcess&) = delete;

  /// The child's next line, or "" when it closed its output or timeout_s passed.
  std::string line(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    for (;;) {
      if (const auto eol = buffer_.find('\n'); eol != std::string::npos) {
        std::string out = buffer_.substr(0, eol);
        buffer_.erase(0, eol + 1);
        return out;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      pollfd fd{from_, POLLIN, 0};
      if (left <= 0 || ::poll(&fd, 1, static_cast<int>(left)) <= 0) return "";
      char chunk[4096];
      const ssize_t n = ::read(from_, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  void say(const std::string& word) {
    const std::string text = word + "\n";
    if (::write(to_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
      throw std::runtime_error("setpoint monitor: it went away");
    }
  }

 private:
  static std::vector<std::string> own_command_line() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::vector<std::string> args;
    std::string arg;
    while (std::getline(in, arg, '\0')) args.push_back(arg);
    return args;
  }

  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  std::string buffer_;
};

// "stop", then the child's answer (see SetpointMonitorProcess).
void read_arrivals(SetpointMonitorProcess& monitor, std::vector<double>* arrivals_s, std::uint64_t* gaps) {
  monitor.say("stop");
  const std::string gaps_line = monitor.line(30.0), count_line = monitor.line(30.0);
  unsigned long long g = 0, n = 0;
  if (std::sscanf(gaps_line.c_str(), "gaps %llu", &g) != 1 || std::sscanf(count_line.c_str(), "arrivals %llu", &n) != 1) {
    throw std::runtime_error("setpoint monitor: no figures from it (got '" + gaps_line + "')");
  }
  *gaps = g;
  arrivals_s->reserve(n);
  for (unsigned long long k = 0; k < n; ++k) arrivals_s->push_back(std::stod(monitor.line(30.0)));
}

struct ClientResult {
  std::vector<double> round_trips_us;
  std::uint64_t lost = 0;         // no reply within the timeout (or not written)
  std::uint64_t crossed = 0;      // a reply for another request
  std::uint64_t not_ok = 0;       // answered, but not PlanReply OK
  std::uint64_t stray = 0;        // replies that matched no outstanding request
};

nlohmann::json percentiles(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return nullptr;
  return {{"p50", percentile_of_sorted(v, 50)}, {"p99", percentile_of_sorted(v, 99)},
          {"p999", percentile_of_sorted(v, 99.9)}, {"max", v.back()}};
}

}  // namespace

int RunPlanLoad(const PlanLoadOptions& o) {
  if (o.clients < 1 || o.clients > 64) {
    throw std::invalid_argument("--clients = " + std::to_string(o.clients) + ": must be in [1, 64]");
  }
  if (!(o.seconds > 0.0 && o.seconds <= 3600.0)) {
    throw std::invalid_argument("--seconds = " + std::to_string(o.seconds) + ": must be in (0, 3600]");
  }
  if (!(o.setpoint_rate_hz >= 0.0 && o.setpoint_rate_hz <= 2000.0)) {
    throw std::invalid_argument("--setpoint-rate = " + std::to_string(o.setpoint_rate_hz) + ": must be in [0, 2000] Hz");
  }
  if (o.monitor_priority < 0 || o.monitor_priority > 99) {
    throw std::invalid_argument("--monitor-priority = " + std::to_string(o.monitor_priority) + ": must be in [0, 99]");
  }
  if (o.service_pid < 0 || (o.service_pid > 0 && rss_kib(o.service_pid) < 0)) {
    throw std::invalid_argument("--service-pid = " + std::to_string(o.service_pid) + ": no such process to sample");
  }

  // The controller's setpoint stream, as the bridge sees it, read in a process of its own.
  std::unique_ptr<SetpointMonitorProcess> monitor;
  if (o.setpoint_rate_hz > 0.0) {
    monitor = std::make_unique<SetpointMonitorProcess>();
    if (monitor->line(60.0) != "matched") {
      throw std::runtime_error("--setpoint-rate: the setpoint monitor did not start reading on " + o.where +
                               " (its message is above)");
    }
  }
  transport::Participant participant(transport::ForEnclave(o.dds, "operator"), "dockplan plan-bench clients");
  std::vector<std::unique_ptr<transport::PlanClient>> clients;
  const int client_objects = o.shared_client ? 1 : o.clients;
  for (int c = 0; c < client_objects; ++c) clients.push_back(std::make_unique<transport::PlanClient>(participant));
  for (auto& client : clients) {
    if (!client->wait_for_service(std::chrono::seconds(60))) {
      throw std::runtime_error("no plan service on " + o.where + " within 60 s");
    }
  }

  std::vector<double> arrivals_s;
  std::uint64_t setpoint_gaps = 0;
  const auto t0 = Clock::now();
  if (monitor) monitor->say("start");
  const std::string load_before = load_average();
  std::atomic<bool> stop{false};
  // RSS once a second.
  std::vector<std::pair<double, long>> rss;
  std::thread sampler;
  if (o.service_pid > 0) {
    sampler = std::thread([&] {
      while (!stop) {
        rss.emplace_back(seconds_since(t0), rss_kib(o.service_pid));
        for (int k = 0; k < 100 && !stop; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.timeout_s));
  std::vector<ClientResult> results(static_cast<std::size_t>(o.clients));
  std::vector<std::thread> threads;
  const auto end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  for (int c = 0; c < o.clients; ++c) {
    threads.emplace_back([&, c] {
      auto& client = *clients[o.shared_client ? 0 : static_cast<std::size_t>(c)];
      auto& r = results[static_cast<std::size_t>(c)];
      r.round_trips_us.reserve(200000);
      msg::PlanRequest request;
      msg::PlanReply reply;
      // Each client asks for its own grid path (u by client, v cycling): a reply for another
      // client's request names another path.
      const double u = 0.05 * (c % 16 - 8);
      for (std::uint64_t k = 0; Clock::now() < end; ++k) {
        const double v = 0.05 * static_cast<double>(k % 5) - 0.1;
        request.heading_rad(std::numbers::pi);
        request.pitch_rad(0.0);
        request.offset_m({u, v});
        reply.offset_given(false);
        const auto sent = Clock::now();
        const transport::CallStatus status = client.call(request, reply, timeout);
        const auto got = Clock::now();
        if (status != transport::CallStatus::kOk) {
          ++r.lost;
          continue;
        }
        r.round_trips_us.push_back(std::chrono::duration<double, std::micro>(got - sent).count());
        const bool same = reply.id().client_id() == request.id().client_id() &&
                          reply.id().sequence_number() == request.id().sequence_number();
        if (!same) {
          ++r.crossed;
          continue;
        }
        if (reply.status() != msg::PlanReply_Constants::OK) {
          ++r.not_ok;
          continue;
        }
        if (!reply.offset_given() || !reply.offset_on_grid() || std::abs(reply.offset_path_u_m() - u) > 1e-6 ||
            std::abs(reply.offset_path_v_m() - v) > 1e-6) {
          ++r.crossed;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < clients.size(); ++k) results[k].stray = clients[k]->stray_replies();
  const double measured_s = seconds_since(t0);
  if (monitor) read_arrivals(*monitor, &arrivals_s, &setpoint_gaps);
  stop = true;
  if (sampler.joinable()) sampler.join();
  const std::string load_after = load_average();

  std::vector<double> all;
  ClientResult total;
  for (auto& r : results) {
    all.insert(all.end(), r.round_trips_us.begin(), r.round_trips_us.end());
    total.lost += r.lost;
    total.crossed += r.crossed;
    total.not_ok += r.not_ok;
    total.stray += r.stray;
  }

  nlohmann::json out;
  out["clients"] = o.clients;
  out["plan_clients"] = clients.size();
  out["seconds"] = measured_s;
  out["where"] = o.where;
  out["replies"] = all.size();
  out["replies_per_s"] = static_cast<double>(all.size()) / measured_s;
  out["lost"] = total.lost;
  out["crossed"] = total.crossed;
  out["not_ok"] = total.not_ok;
  out["stray"] = total.stray;
  out["round_trip_us"] = percentiles(all);
  out["load_average_before"] = load_before;
  out["load_average_after"] = load_after;
  if (o.setpoint_rate_hz > 0.0) {
    std::vector<double> errors_us;
    const double period = 1.0 / o.setpoint_rate_hz;
    for (std::size_t k = 1; k < arrivals_s.size(); ++k) {
      errors_us.push_back(std::abs(arrivals_s[k] - arrivals_s[k - 1] - period) * 1e6);
    }
    out["setpoints"] = {{"rate_hz", o.setpoint_rate_hz},
                        {"monitor_priority", o.monitor_priority},
                        {"received", arrivals_s.size()},
                        {"expected", static_cast<std::uint64_t>(std::floor(measured_s * o.setpoint_rate_hz))},
                        {"sequence_gaps", setpoint_gaps},
                        {"period_error_us", percentiles(errors_us)}};
  }
  if (o.service_pid > 0) {
    long at_10 = -1, at_end = -1;
    double at_10_s = 0.0, at_end_s = 0.0;
    for (const auto& [t, kib] : rss) {
      if (at_10 < 0 && t >= 10.0 && kib > 0) at_10 = kib, at_10_s = t;
      if (kib > 0) at_end = kib, at_end_s = t;
    }
    out["service_rss_kib"] = {{"pid", o.service_pid},
                              {"at_s", at_10_s},
                              {"at", at_10},
                              {"end_s", at_end_s},
                              {"end", at_end},
                              {"growth_percent", at_10 > 0 ? 100.0 * static_cast<double>(at_end - at_10) / static_cast<double>(at_10)
                                                           : std::nan("")}};
  }

  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    const auto& rt = out["round_trip_us"];
    std::printf("plan load on %s: %d clients (%zu PlanClient %s) for %.1f s, %zu replies (%.0f/s); lost %llu, crossed %llu, "
                "not OK %llu, stray %llu\n",
                o.where.c_str(), o.clients, clients.size(), clients.size() == 1 ? "object" : "objects", measured_s, all.size(), out["replies_per_s"].get<double>(),
                static_cast<unsigned long long>(total.lost), static_cast<unsigned long long>(total.crossed),
                static_cast<unsigned long long>(total.not_ok), static_cast<unsigned long long>(total.stray));
    if (!rt.is_null()) {
      std::printf("plan round trip: p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us\n", rt["p50"].get<double>(),
                  rt["p99"].get<double>(), rt["p999"].get<double>(), rt["max"].get<double>());
    }
    if (out.contains("setpoints")) {
      const auto& s = out["setpoints"];
      const auto& e = s["period_error_us"];
      std::printf("setpoints at %g Hz: %llu received of %llu, %llu sequence gaps", o.setpoint_rate_hz,
                  s["received"].get<unsigned long long>(), s["expected"].get<unsigned long long>(),
                  s["sequence_gaps"].get<unsigned long long>());
      if (!e.is_null()) {
        std::printf("; period error p50 %.1f us  p99 %.1f us  max %.1f us", e["p50"].get<double>(), e["p99"].get<double>(),
                    e["max"].get<double>());
      }
      std::printf("\n");
    }
    if (out.contains("service_rss_kib")) {
      const auto& m = out["service_rss_kib"];
      std::printf("service RSS: %ld KiB at %.0f s, %ld KiB at %.0f s (%+.2f %%)\n", m["at"].get<long>(), m["at_s"].get<double>(),
                  m["end"].get<long>(), m["end_s"].get<double>(), m["growth_percent"].get<double>());
    }
    std::printf("load average before %s, after %s\n", load_before.c_str(), load_after.c_str());
  }
  return total.lost == 0 && total.crossed == 0 ? 0 : 1;
}

void ReapChild(pid_t pid, std::chrono::milliseconds grace) {
  const auto deadline = Clock::now() + grace;
  while (Clock::now() < deadline) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

int RunSetpointMonitor(const PlanLoadOptions& o) {
  auto participant = with_fifo_priority(o.monitor_priority, [&] {
    return std::make_unique<transport::Participant>(transport::ForEnclave(o.dds, "bridge"), "dockplan plan-bench setpoints");
  });
  std::mutex mutex;
  std::vector<double> arrivals_s;
  arrivals_s.reserve(static_cast<std::size_t>(o.setpoint_rate_hz * (o.seconds + 5.0)));
  std::uint64_t gaps = 0, last_seq = 0;
  bool recording = false;
  Clock::time_point t0;
  transport::Reader<msg::JointSetpointPubSubType> reader(
      *participant, transport::topics::kJointSetpoint, transport::qos::kStreamReader,
      [&](msg::JointSetpoint& sp, const eprosima::fastdds::dds::SampleInfo&) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex);
        if (!recording) return;
        if (last_seq != 0 && sp.seq() != last_seq + 1) ++gaps;
        last_seq = sp.seq();
        arrivals_s.push_back(std::chrono::duration<double>(now - t0).count());
      });
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (reader.matched().count() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (reader.matched().count() == 0) {
    std::cerr << "dockplan plan-bench: setpoint monitor: no setpoint stream on " << o.where << " within 30 s\n";
    return 1;
  }
  std::cout << "matched" << std::endl;
  std::string word;
  if (!std::getline(std::cin, word) || word != "start") return 1;
  {
    std::lock_guard lock(mutex);
    t0 = Clock::now();
    recording = true;
  }
  std::getline(std::cin, word);  // "stop", or the parent went away
  std::vector<double> out;
  {
    std::lock_guard lock(mutex);
    recording = false;
    out.swap(arrivals_s);
  }
  std::printf("gaps %llu\narrivals %zu\n", static_cast<unsigned long long>(gaps), out.size());
  for (double t : out) std::printf("%.9f\n", t);
  std::fflush(stdout);
  return 0;
}

}  // namespace dockplan::apps
