// dockplan plan-bench --clients N --seconds S: see plan_load.hpp.

#include "plan_load.hpp"

#include <pthread.h>
#include <sched.h>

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

  transport::Participant participant(transport::ForEnclave(o.dds, "operator"), "dockplan plan-bench clients");
  std::vector<std::unique_ptr<transport::PlanClient>> clients;
  const int client_objects = o.shared_client ? 1 : o.clients;
  for (int c = 0; c < client_objects; ++c) clients.push_back(std::make_unique<transport::PlanClient>(participant));
  for (auto& client : clients) {
    if (!client->wait_for_service(std::chrono::seconds(60))) {
      throw std::runtime_error("no plan service on " + o.where + " within 60 s");
    }
  }

  // The controller's setpoint stream, as the bridge sees it.
  std::unique_ptr<transport::Participant> monitor_participant;
  std::unique_ptr<transport::Reader<msg::JointSetpointPubSubType>> monitor;
  std::mutex monitor_mutex;
  std::vector<double> arrivals_s;
  std::uint64_t setpoint_gaps = 0, last_seq = 0;
  std::atomic<bool> recording{false};
  const auto t0 = Clock::now();
  if (o.setpoint_rate_hz > 0.0) {
    arrivals_s.reserve(static_cast<std::size_t>(o.setpoint_rate_hz * (o.seconds + 5.0)));
    monitor_participant = with_fifo_priority(o.monitor_priority, [&] {
      return std::make_unique<transport::Participant>(transport::ForEnclave(o.dds, "bridge"), "dockplan plan-bench setpoints");
    });
    monitor = std::make_unique<transport::Reader<msg::JointSetpointPubSubType>>(
        *monitor_participant, transport::topics::kJointSetpoint, transport::qos::kStreamReader,
        [&](msg::JointSetpoint& sp, const eprosima::fastdds::dds::SampleInfo&) {
          const double now = seconds_since(t0);
          if (!recording) return;
          std::lock_guard lock(monitor_mutex);
          if (last_seq != 0 && sp.seq() != last_seq + 1) ++setpoint_gaps;
          last_seq = sp.seq();
          arrivals_s.push_back(now);
        });
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (monitor->matched().count() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (monitor->matched().count() == 0) throw std::runtime_error("--setpoint-rate: no setpoint stream on " + o.where + " within 30 s");
  }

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
  recording = true;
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
  recording = false;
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
    std::lock_guard lock(monitor_mutex);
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

}  // namespace dockplan::apps
