// dockplan serve: the planner as a DDS service. Loads an analysis (analysis.json) or computes it
// from a model and a study (with progress, optionally cached), then answers PlanRequests until
// SIGINT/SIGTERM, and publishes the docking status. Directions outside the study but within
// --on-demand-bound-deg are analysed on demand, on a thread of their own, and cached in memory.

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/cached_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/on_demand_planner.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "model_flags.hpp"
#include "stop_signals.hpp"

namespace dockplan::apps {
namespace {

struct ServeArgs {
  ModelFlags model;
  std::string study = default_study("quick");
  std::string cache;
  std::string analysis;
  double max_direction_error_deg = 5.0;
  double on_demand_bound_deg = 20.0;
  int on_demand_cache = 16;
  bool fixed_reply = false;
  bool no_controller = false;
  double rate_hz = 100.0;
  double status_rate_hz = 10.0;
  double state_timeout_s = 0.0;  // 0: derived from the sources (ControllerOptions)
  double joint_state_timeout_s = 0.25;
  int realtime_priority = 0;
  DdsFlags dds;
};

void progress(std::string_view line) { std::cerr << "dockplan serve: " << line << "\n"; }

planner::Analysis compute_analysis(const ServeArgs& args, const solver::KinematicChain& chain,
                                   const planner::Study& study) {
  planner::ModelFiles files = planner::find_model_files(args.model.model);
  for (const auto& dir : args.model.package_paths) files.package_paths.emplace_back(dir);
  planner::AnalysisOptions options;
  options.progress = progress;
  std::optional<planner::AnalysisCache> cache;
  if (!args.cache.empty()) cache.emplace(args.cache);
  // A private scratch folder for the result files: the service keeps only the Analysis.
  const std::filesystem::path dir =
      (cache ? cache->root() : std::filesystem::temp_directory_path()) / (".serve-" + std::to_string(::getpid()));
  struct RemoveDir {
    const std::filesystem::path& dir;
    ~RemoveDir() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } remove_dir{dir};
  progress("analysing study '" + study.name + "' (" + std::to_string(study.directions.size()) +
           " directions) on model " + chain.model_name());
  planner::CachedAnalysisOutcome outcome;
  planner::Analysis analysis =
      planner::analyze_cached(chain, files, study, options, cache ? &*cache : nullptr, dir, &outcome);
  for (const auto& line : outcome.clearance_warnings) progress("warning: " + line);
  if (outcome.restored) {
    progress("analysis restored from the cache " + (cache->root() / outcome.key).string());
  } else if (cache) {
    if (!outcome.rejected_entry.empty()) {
      progress("warning: the cached analysis could not be used (" + outcome.rejected_entry + "); recomputed");
    }
    progress(outcome.stored ? "analysis cached in " + (cache->root() / outcome.key).string()
                            : "warning: the cache could not be written");
  }
  return analysis;
}

std::string on_demand_description(double bound_deg) {
  return fmt::format("up to {:g} deg from the study", bound_deg);
}

int serve(const ServeArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options("planner");  // flags checked before any work
  if (!(args.max_direction_error_deg >= 0.0 && args.max_direction_error_deg <= 180.0)) {
    throw std::invalid_argument("--max-direction-error-deg = " +
                                std::to_string(args.max_direction_error_deg) + ": must be in [0, 180]");
  }
  if (!(args.on_demand_bound_deg >= 0.0 && args.on_demand_bound_deg <= 180.0)) {
    throw std::invalid_argument("--on-demand-bound-deg = " + std::to_string(args.on_demand_bound_deg) +
                                ": must be in [0, 180] (0: off)");
  }
  if (args.on_demand_cache < 1) {
    throw std::invalid_argument("--on-demand-cache = " + std::to_string(args.on_demand_cache) + ": must be >= 1");
  }
  // The chain's root and tip: the flags, or what the study (or the served analysis' study) names.
  std::optional<planner::Study> study;
  std::optional<planner::Analysis> from_file;
  if (args.analysis.empty()) {
    study = planner::load_study(args.study);
  } else {
    from_file = planner::read_analysis_file(args.analysis);
  }
  const planner::Study& chain_study = study ? *study : from_file->study;
  const solver::ChainOptions chain_options = args.model.chain_options(chain_study.root_link, chain_study.tip_link);
  const auto chain = solver::KinematicChain::FromUrdfFile(args.model.model, chain_options);
  if (study) {
    study->root_link = chain_options.root_link;
    study->tip_link = chain_options.tip_link;
  }
  const planner::Analysis analysis = study ? compute_analysis(args, chain, *study) : std::move(*from_file);
  planner::check_analysis_model(analysis, planner::find_model_files(args.model.model));
  // On-demand solves re-analyse with the analysis' study: it must suit this arm as a study file must.
  if (!args.analysis.empty()) planner::check_study_reach(analysis.study, chain, args.analysis, "study.");
  planner::PlanLookupOptions lookup_options;
  lookup_options.max_direction_error_rad = args.max_direction_error_deg * std::numbers::pi / 180.0;
  planner::OnDemandOptions on_demand_options;
  on_demand_options.bound_rad = args.on_demand_bound_deg * std::numbers::pi / 180.0;
  on_demand_options.cache_directions = args.on_demand_cache;
  on_demand_options.log = progress;
  const bool controller_on = !args.no_controller && !args.fixed_reply;
  transport::DockingNodeOptions node_options;
  node_options.rate_hz = args.rate_hz;
  node_options.status_rate_hz = args.status_rate_hz;
  node_options.realtime_priority = args.realtime_priority;
  transport::Validate(node_options);
  planner::docking::ControllerOptions controller_options;
  controller_options.rate_hz = args.rate_hz;
  controller_options.state_timeout_s = args.state_timeout_s;
  controller_options.joint_state_timeout_s = args.joint_state_timeout_s;
  // On-demand solves and the preparation motion check collisions as the study did: the arm's
  // collision model is needed.
  std::optional<solver::ClearanceModel> clearance;
  if (analysis.study.collision_checking && !args.fixed_reply &&
      (on_demand_options.bound_rad > 0.0 || controller_on)) {
    clearance = args.model.clearance(chain, "serve");
  }

  sigset_t signals = block_stop_signals();
  transport::Participant participant(dds, "dockplan serve");
  std::unique_ptr<transport::PlanServer> server;
  std::unique_ptr<transport::ServiceServer<transport::PlanService>> fixed;
  std::unique_ptr<planner::PlanLookup> fixed_lookup;
  if (args.fixed_reply) {
    // A bare DDS round trip for plan-bench: one reply computed now, copied to every request.
    fixed_lookup = std::make_unique<planner::PlanLookup>(analysis, chain, lookup_options);
    msg::PlanRequest request;
    request.heading_rad(std::numbers::pi);
    request.offset_m({0.1, 0.0});
    auto reply = std::make_shared<msg::PlanReply>();
    transport::PlanServer::Answer(*fixed_lookup, request, reply.get());
    fixed = std::make_unique<transport::ServiceServer<transport::PlanService>>(
        participant, [reply](const msg::PlanRequest&, msg::PlanReply& out) { out = *reply; });
  } else {
    server = std::make_unique<transport::PlanServer>(
        participant, std::make_unique<planner::OnDemandPlanner>(analysis, chain, clearance ? &*clearance : nullptr,
                                                                lookup_options, on_demand_options));
  }
  std::unique_ptr<planner::docking::DockingController> controller;
  std::unique_ptr<transport::DockingNode> node;
  if (controller_on) {
    controller = std::make_unique<planner::docking::DockingController>(
        chain, analysis, clearance ? &*clearance : nullptr, controller_options);
    node = std::make_unique<transport::DockingNode>(participant, *controller, node_options,
                                                    analysis.model_sha256, &server->status_writer(),
                                                    [](const std::string& line) { progress(line); });
    std::fprintf(stderr,
                 "dockplan serve: docking controller at %g Hz (status %g Hz, state timeout %s, "
                 "joint-state timeout %g s); `dockplan command start --heading DEG --pitch DEG` "
                 "starts a docking\n",
                 args.rate_hz, args.status_rate_hz,
                 args.state_timeout_s > 0.0 ? (std::to_string(args.state_timeout_s) + " s").c_str()
                                            : "from the sources' rates",
                 args.joint_state_timeout_s);
  }
  std::fprintf(stderr,
               "dockplan serve: serving %zu directions of study '%s' (model %s) on %s%s; on-demand "
               "solving %s; SIGINT/SIGTERM stops\n",
               analysis.directions.size(), analysis.study.name.c_str(), analysis.model_name.c_str(),
               args.dds.describe().c_str(), args.fixed_reply ? " (fixed reply)" : "",
               args.fixed_reply || args.on_demand_bound_deg <= 0.0
                   ? "off"
                   : on_demand_description(args.on_demand_bound_deg).c_str());
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  const std::uint64_t served = server ? server->service().served() : fixed->served();
  node.reset();  // the tick stops before the controller and the status writer go
  controller.reset();
  server.reset();
  fixed.reset();
  std::fprintf(stderr, "dockplan serve: %s: stopped after %llu %s\n",
               signal_number == SIGINT ? "SIGINT" : "SIGTERM",
               static_cast<unsigned long long>(served), served == 1 ? "request" : "requests");
  return 0;
}

}  // namespace

Command add_serve_command(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* sub = app.add_subcommand("serve", "Answer plan requests over DDS (loopback by default)");
  add_model_flags(sub, &args->model, "URDF of the arm (limits: <stem>.joint_limits.yaml)");
  sub->add_option("--study", args->study, "study YAML to analyse at start")->capture_default_str();
  sub->add_option("--cache", args->cache,
                  "cache folder: reuse the analysis of the same model and study");
  sub->add_option("--analysis", args->analysis,
                  "serve this analysis.json instead of analysing --study");
  sub->add_option("--max-direction-error-deg", args->max_direction_error_deg,
                  "farthest a request may be from an analysed direction, deg")
      ->capture_default_str();
  sub->add_option("--on-demand-bound-deg", args->on_demand_bound_deg,
                  "farthest a request may be from the study's directions and still be analysed on "
                  "demand (beyond --max-direction-error-deg), deg; 0: off")
      ->capture_default_str();
  sub->add_option("--on-demand-cache", args->on_demand_cache,
                  "directions solved on demand kept in memory (least recently used dropped)")
      ->capture_default_str();
  sub->add_flag("--fixed-reply", args->fixed_reply,
                "benchmark baseline: answer every request with one precomputed reply");
  sub->add_flag("--no-controller", args->no_controller,
                "plans only: no docking controller (no setpoints, no command service)");
  sub->add_option("--rate", args->rate_hz, "controller rate: joint setpoints per second, Hz (1-2000)")
      ->capture_default_str();
  sub->add_option("--status-rate", args->status_rate_hz,
                  "docking status publications per second besides phase changes, Hz (0: changes only)")
      ->capture_default_str();
  sub->add_option("--state-timeout", args->state_timeout_s,
                  "an AuvState older than this is stale (FALLBACK while docking), s; 0: 2.5 arrival "
                  "periods of the promptest navigation source plus its latency, within [0.5, 5] s")
      ->capture_default_str();
  sub->add_option("--joint-state-timeout", args->joint_state_timeout_s,
                  "joint states older than this are stale (FALLBACK while docking), s")
      ->capture_default_str();
  sub->add_option("--realtime-priority", args->realtime_priority,
                  "SCHED_FIFO priority of the controller's tick thread, 1-99 (0: default scheduler)")
      ->capture_default_str();
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return serve(*args); }};
}

}  // namespace dockplan::apps
