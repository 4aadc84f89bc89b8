// dockplan plan-bench: plan round-trip latency over DDS, against a running service or against
// services it starts itself on loopback; with --start-service it also measures, in the same run,
// a bare Fast DDS round trip (a service that copies one precomputed reply: same payload, no
// lookup), interleaved in blocks with the plan round trips so both see the same machine.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "latency_stats.hpp"
#include "plan_load.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"

extern char** environ;

namespace dockplan::apps {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchArgs {
  int requests = 5000;
  int warmup = 200;
  bool json = false;
  bool start_service = false;
  bool no_baseline = false;
  std::string analysis;
  std::string model;
  std::string study;
  std::string cache;
  double timeout_s = 1.0;
  // Load mode (plan_load.hpp): set by --clients or --seconds.
  int clients = 0;
  double seconds = 0.0;
  int service_pid = 0;
  double setpoint_rate_hz = 0.0;
  int monitor_priority = 0;
  bool shared_client = false;
  bool as_setpoint_monitor = false;
  DdsFlags dds;
};

/// A `dockplan serve` child; stopped with SIGTERM (then SIGKILL after 10 s) when destroyed. Its
/// stderr is ours, or a log file when `log` is not empty (so two services' progress never mix).
class ServiceProcess {
 public:
  explicit ServiceProcess(const std::vector<std::string>& args, std::filesystem::path log = {})
      : log_(std::move(log)) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!log_.empty()) {
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    const int error = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) throw std::runtime_error("could not start `dockplan serve`");
  }
  ~ServiceProcess() {
    if (!log_.empty()) {
      std::error_code ignored;
      std::filesystem::remove(log_, ignored);
    }
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    ReapChild(pid_, std::chrono::seconds(10));
  }
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;
  bool running() const { return waitpid(pid_, nullptr, WNOHANG) == 0; }
  pid_t pid() const { return pid_; }
  /// The last line the child wrote to its log (empty without a log).
  std::string last_log_line() const {
    std::ifstream in(log_);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    return last;
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
};

struct Stats {
  double p50_us, p99_us, max_us, mean_us;
};

Stats stats(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  double sum = 0.0;
  for (double v : us) sum += v;
  return {percentile_of_sorted(us, 50), percentile_of_sorted(us, 99), us.back(), sum / static_cast<double>(us.size())};
}

nlohmann::json stats_json(const Stats& s) {
  return {{"p50_us", s.p50_us}, {"p99_us", s.p99_us}, {"max_us", s.max_us}, {"mean_us", s.mean_us}};
}

/// One endpoint under test: a participant on its domain and a client.
struct Target {
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<transport::PlanClient> client;
  std::vector<double> round_trips_us;
};

// Nothing when no plan service matched within wait_s.
std::optional<Target> connect(transport::ParticipantOptions options, int domain, const ServiceProcess* process,
                              double wait_s) {
  options.domain_id = domain;
  Target target;
  target.participant = std::make_unique<transport::Participant>(options, "dockplan plan-bench");
  target.client = std::make_unique<transport::PlanClient>(*target.participant);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  while (!target.client->wait_for_service(std::chrono::milliseconds(100))) {
    if (process && !process->running()) {
      const std::string last = process->last_log_line();
      throw std::runtime_error("the `dockplan serve` it started on domain " + std::to_string(domain) + " exited" +
                               (last.empty() ? std::string() : ": " + last));
    }
    if (Clock::now() > deadline) return std::nullopt;
  }
  return target;
}

// count requests on target; round trips (µs) appended unless warmup.
void measure(Target& target, int count, bool record, std::chrono::nanoseconds timeout, int* failures) {
  msg::PlanRequest request;
  msg::PlanReply reply;
  for (int r = 0; r < count; ++r) {
    request.heading_rad(std::numbers::pi);
    request.pitch_rad(0.0);
    request.offset_m({0.1 * (r % 5 - 2), 0.1 * (r % 3 - 1)});
    const auto start = Clock::now();
    const transport::CallStatus status = target.client->call(request, reply, timeout);
    const auto stop = Clock::now();
    if (status != transport::CallStatus::kOk) {
      ++*failures;
      continue;
    }
    if (record) target.round_trips_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }
}

std::vector<std::string> serve_args(const BenchArgs& args, int domain, bool fixed_reply) {
  std::vector<std::string> out{"dockplan", "serve", "--domain", std::to_string(domain), "--transport",
                               args.dds.transport};
  if (!args.analysis.empty()) out.insert(out.end(), {"--analysis", args.analysis});
  if (!args.model.empty()) out.insert(out.end(), {"--model", args.model});
  if (!args.study.empty()) out.insert(out.end(), {"--study", args.study});
  if (!args.cache.empty()) out.insert(out.end(), {"--cache", args.cache});
  if (!args.dds.security.empty()) out.insert(out.end(), {"--security", args.dds.security});
  if (fixed_reply) out.emplace_back("--fixed-reply");
  return out;
}

int load(const BenchArgs& args) {
  if (args.start_service && !args.dds.profile_file.empty()) {
    throw std::invalid_argument("--start-service runs on the loopback profile: drop --dds-profile");
  }
  PlanLoadOptions options;
  options.clients = args.clients > 0 ? args.clients : 16;
  options.seconds = args.seconds > 0.0 ? args.seconds : 60.0;
  options.timeout_s = args.timeout_s;
  options.service_pid = static_cast<pid_t>(args.service_pid);
  options.setpoint_rate_hz = args.setpoint_rate_hz;
  options.monitor_priority = args.monitor_priority;
  options.shared_client = args.shared_client;
  options.dds = args.dds.options();
  options.where = args.dds.describe();
  options.json = args.json;
  if (args.as_setpoint_monitor) return RunSetpointMonitor(options);
  std::unique_ptr<ServiceProcess> service;
  if (args.start_service) {
    if (args.service_pid != 0) throw std::invalid_argument("--service-pid: not with --start-service (its child is sampled)");
    service = std::make_unique<ServiceProcess>(serve_args(args, args.dds.domain, false));
    options.service_pid = service->pid();
    connect(transport::ForEnclave(options.dds, "operator"), args.dds.domain, service.get(), 600.0);
  }
  return RunPlanLoad(options);
}

int bench(const BenchArgs& args) {
  if (args.clients != 0 || args.seconds != 0.0) return load(args);
  if (args.requests < 1) throw std::invalid_argument("--requests = " + std::to_string(args.requests) + ": must be >= 1");
  if (args.warmup < 0) throw std::invalid_argument("--warmup = " + std::to_string(args.warmup) + ": must be >= 0");
  const transport::ParticipantOptions options = args.dds.options("operator");
  if (args.start_service && !args.dds.profile_file.empty()) {
    throw std::invalid_argument("--start-service runs on the loopback profile: drop --dds-profile");
  }
  const bool with_baseline = args.start_service && !args.no_baseline;
  if (with_baseline && args.dds.domain + 1 > 232) throw std::invalid_argument("--domain: the baseline needs domain + 1 <= 232");
  // One service at a time: the plan service (its progress on our stderr) is up before the
  // baseline starts, and the baseline's progress goes to a log file, shown only if it fails.
  std::unique_ptr<ServiceProcess> plan_process, bare_process;
  if (args.start_service) plan_process = std::make_unique<ServiceProcess>(serve_args(args, args.dds.domain, false));
  const double wait_s = args.start_service ? 600.0 : std::min(args.timeout_s * 5.0, 30.0);
  std::optional<Target> found = connect(options, args.dds.domain, plan_process.get(), wait_s);
  if (!found) {
    std::fprintf(stderr,
                 "dockplan plan-bench: no plan service answered within %.1f s on %s. Is `dockplan serve` "
                 "running with the same --domain and --transport/--dds-profile? (--start-service starts one)\n",
                 wait_s, args.dds.describe().c_str());
    return kExitUsage;
  }
  Target plan = std::move(*found);
  std::optional<Target> bare;
  if (with_baseline) {
    const auto log = std::filesystem::temp_directory_path() /
                     ("dockplan-plan-bench-baseline-" + std::to_string(::getpid()) + ".log");
    bare_process = std::make_unique<ServiceProcess>(serve_args(args, args.dds.domain + 1, true), log);
    std::fprintf(stderr, "dockplan plan-bench: plan service ready; starting the bare baseline service on domain %d\n",
                 args.dds.domain + 1);
    bare = connect(options, args.dds.domain + 1, bare_process.get(), 600.0);
    if (!bare) throw std::runtime_error("the baseline service it started did not answer within 600 s");
  }

  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(args.timeout_s));
  int failures = 0;
  measure(plan, args.warmup, false, timeout, &failures);
  if (bare) measure(*bare, args.warmup, false, timeout, &failures);
  constexpr int kBlocks = 10;  // interleaved, so drift of the machine hits both alike
  for (int b = 0; b < kBlocks; ++b) {
    const int count = args.requests / kBlocks + (b < args.requests % kBlocks ? 1 : 0);
    measure(plan, count, true, timeout, &failures);
    if (bare) measure(*bare, count, true, timeout, &failures);
  }
  if (plan.round_trips_us.empty()) throw std::runtime_error("no request was answered");
  const Stats plan_stats = stats(plan.round_trips_us);
  std::optional<Stats> bare_stats;
  if (bare && !bare->round_trips_us.empty()) bare_stats = stats(bare->round_trips_us);

  if (args.json) {
    nlohmann::json out = stats_json(plan_stats);
    out["requests"] = plan.round_trips_us.size();
    out["transport"] = args.dds.profile_file.empty() ? args.dds.transport : "profile";
    out["failed_requests"] = failures;
    out["bare_fastdds"] = bare_stats ? stats_json(*bare_stats) : nlohmann::json(nullptr);
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("plan round trip over %s, %zu %s (%d failed): p50 %.1f us  p99 %.1f us  max %.1f us  mean %.1f us\n",
                args.dds.describe().c_str(), plan.round_trips_us.size(),
                plan.round_trips_us.size() == 1 ? "request" : "requests", failures, plan_stats.p50_us,
                plan_stats.p99_us, plan_stats.max_us, plan_stats.mean_us);
    if (bare_stats) {
      std::printf("bare Fast DDS round trip (same payload, no lookup), same run: p50 %.1f us  p99 %.1f us  max %.1f us\n",
                  bare_stats->p50_us, bare_stats->p99_us, bare_stats->max_us);
    }
  }
  return failures == 0 ? kExitOk : kExitError;
}

}  // namespace

Command add_plan_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("plan-bench", "Measure plan round-trip latency over DDS");
  sub->add_option("--requests", args->requests, "measured requests")->capture_default_str();
  sub->add_option("--warmup", args->warmup, "requests before measuring")->capture_default_str();
  sub->add_option("--timeout", args->timeout_s, "per-request timeout, s")->capture_default_str();
  sub->add_flag("--json", args->json, "print JSON (p50_us, p99_us, max_us, requests, transport)");
  sub->add_flag("--start-service", args->start_service,
                "start `dockplan serve` children on loopback (plan service on --domain, bare baseline on --domain + 1)");
  sub->add_flag("--no-baseline", args->no_baseline, "with --start-service: skip the bare Fast DDS baseline");
  sub->add_option("--analysis", args->analysis, "with --start-service: the analysis.json to serve");
  sub->add_option("--model", args->model, "with --start-service: the model to serve");
  sub->add_option("--study", args->study, "with --start-service: the study to analyse");
  sub->add_option("--cache", args->cache, "with --start-service: the analysis cache folder");
  sub->add_option("--clients", args->clients,
                  "load mode: this many concurrent clients ask for --seconds (default 16 when --seconds is given)");
  sub->add_option("--seconds", args->seconds, "load mode: how long, s (default 60 when --clients is given)");
  sub->add_option("--service-pid", args->service_pid, "load mode: sample this service process's RSS every second");
  sub->add_option("--setpoint-rate", args->setpoint_rate_hz,
                  "load mode: time the controller's rt/dockplan/joint_setpoint stream against this rate, Hz");
  sub->add_flag("--shared-client", args->shared_client,
                "load mode: the client threads share one PlanClient instead of one each");
  sub->add_option("--monitor-priority", args->monitor_priority,
                  "load mode: SCHED_FIFO priority 1-99 of the setpoint reader's DDS threads, as a real-time bridge "
                  "runs them (0: default scheduler; needs root or CAP_SYS_NICE)")
      ->capture_default_str();
  // Internal: how plan-bench starts its setpoint monitor child (PlanLoadOptions::as_setpoint_monitor).
  sub->add_flag("--as-setpoint-monitor", args->as_setpoint_monitor)->group("");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return bench(*args); }};
}

}  // namespace dockplan::apps
