// dockplan serve: the planner as a DDS service. Loads an analysis (analysis.json) or computes it
// from a model and a study (with progress, optionally cached), then answers PlanRequests until
// SIGINT/SIGTERM, and publishes the docking status.

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/clearance.hpp"
#include "dockplan/solver/kinematic_chain.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "model_paths.hpp"

namespace dockplan::apps {
namespace {

struct ServeArgs {
  std::string model = default_model();
  std::string study = default_study("quick");
  std::string cache;
  std::string analysis;
  double max_direction_error_deg = 5.0;
  bool fixed_reply = false;
  DdsFlags dds;
};

// --- analysis.json reading (format dockplan.analysis/1, as planner::write_analysis_json writes
// it). Only what serving needs is read; every size is checked against the grid.

class AnalysisReader {
 public:
  explicit AnalysisReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error(file_ + ": " + field + ": " + what);
  }
  const nlohmann::json& at(const nlohmann::json& object, const std::string& key,
                           const std::string& where) const {
    if (!object.is_object() || !object.contains(key)) fail(where + key, "missing");
    return object.at(key);
  }
  template <class T>
  T get(const nlohmann::json& object, const std::string& key, const std::string& where) const {
    try {
      return at(object, key, where).get<T>();
    } catch (const nlohmann::json::exception& e) {
      fail(where + key, std::string("wrong type (") + e.what() + ")");
    }
  }
  template <class T>
  std::vector<T> array(const nlohmann::json& object, const std::string& key, std::size_t size,
                       const std::string& where) const {
    auto values = get<std::vector<T>>(object, key, where);
    if (values.size() != size) {
      fail(where + key, "has " + std::to_string(values.size()) + " values, expected " +
                            std::to_string(size));
    }
    return values;
  }
  std::optional<planner::OptimalPath> optimal(const nlohmann::json& object, const std::string& key,
                                              const std::string& where) const {
    const nlohmann::json& value = at(object, key, where);
    if (value.is_null()) return std::nullopt;
    const std::string inner = where + key + ".";
    return planner::OptimalPath{.u_m = get<double>(value, "u_m", inner),
                                .v_m = get<double>(value, "v_m", inner),
                                .radius_m = get<double>(value, "radius_m", inner),
                                .guaranteed_offset_m = get<double>(value, "guaranteed_offset_m", inner),
                                .in_region = value.value("in_region", true)};
  }

  planner::RegionMap region(const nlohmann::json& object, const std::string& key, std::size_t size,
                            const std::string& where) const {
    const nlohmann::json& value = at(object, key, where);
    planner::RegionMap map;
    map.count = get<int>(value, "count", where + key + ".");
    map.label = array<int>(value, "labels", size, where + key + ".");
    for (const auto& c : at(value, "components", where + key + ".")) {
      map.components.push_back({.path_count = c.value("path_count", 0),
                                .u_min_m = c.value("u_min_m", 0.0), .u_max_m = c.value("u_max_m", 0.0),
                                .v_min_m = c.value("v_min_m", 0.0), .v_max_m = c.value("v_max_m", 0.0),
                                .centroid_u_m = c.value("centroid_u_m", 0.0),
                                .centroid_v_m = c.value("centroid_v_m", 0.0)});
    }
    return map;
  }

  planner::DirectionAnalysis direction(const nlohmann::json& d, int n, int dof,
                                       const std::string& where) const {
    planner::DirectionAnalysis out;
    const auto paths = static_cast<std::size_t>(n * n);
    out.direction = {get<double>(d, "heading_deg", where), get<double>(d, "pitch_deg", where)};
    out.offsets_m = array<double>(d, "offsets_m", static_cast<std::size_t>(n), where);
    out.pose_count = array<int>(d, "pose_count", paths, where);
    out.metric_mps = array<double>(d, "metric_mps", paths, where);
    out.best_pose = array<int>(d, "nominal_pose", paths, where);
    out.first_pose.assign(1, 0);
    for (int count : out.pose_count) out.first_pose.push_back(out.first_pose.back() + count);
    const auto& rows = at(d, "poses", where);
    if (!rows.is_array() || static_cast<int>(rows.size()) != out.first_pose.back()) {
      fail(where + "poses", "has " + std::to_string(rows.size()) + " rows, pose_count sums to " +
                                std::to_string(out.first_pose.back()));
    }
    for (std::size_t p = 0; p < rows.size(); ++p) {
      const auto row = rows[p].get<std::vector<double>>();
      if (static_cast<int>(row.size()) != 3 + dof) {
        fail(where + "poses[" + std::to_string(p) + "]",
             "has " + std::to_string(row.size()) + " values, expected i, j, s and " +
                 std::to_string(dof) + " joints");
      }
      planner::AnalyzedPose pose;
      pose.i = static_cast<int>(row[0]);
      pose.j = static_cast<int>(row[1]);
      pose.s_m = row[2];
      pose.q = Eigen::Map<const Eigen::VectorXd>(row.data() + 3, dof);
      out.poses.push_back(pose);
    }
    for (std::size_t k = 0; k < paths; ++k) {
      if (out.best_pose[k] >= static_cast<int>(out.poses.size())) {
        fail(where + "nominal_pose[" + std::to_string(k) + "]",
             std::to_string(out.best_pose[k]) + " is not a pose index");
      }
    }
    out.feasible = region(d, "feasible_region", paths, where);
    out.guaranteed = region(d, "guaranteed_region", paths, where);
    const auto& optimal_paths = at(d, "optimal", where);
    out.mec = optimal(optimal_paths, "mec", where + "optimal.");
    out.inscribed = optimal(optimal_paths, "inscribed", where + "optimal.");
    const auto& spearman = d.value("manipulability_spearman", nlohmann::json());
    out.manipulability_spearman = spearman.is_number() ? spearman.get<double>() : std::nan("");
    return out;
  }

  planner::Analysis read() const {
    std::ifstream in(file_);
    if (!in) fail("file", "cannot be opened");
    nlohmann::json root;
    try {
      root = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      fail("json", e.what());
    }
    const auto format = get<std::string>(root, "format", "");
    if (format != planner::kAnalysisFormat) {
      fail("format", "'" + format + "' is not " + planner::kAnalysisFormat);
    }
    planner::Analysis analysis;
    const auto& model = at(root, "model", "");
    analysis.model_name = get<std::string>(model, "name", "model.");
    analysis.model_sha256 = get<std::string>(model, "sha256", "model.");
    analysis.limits_sha256 = model.value("limits_sha256", std::string());
    analysis.joint_names = get<std::vector<std::string>>(model, "joint_names", "model.");
    const auto& study = at(root, "study", "");
    analysis.study.name = get<std::string>(study, "name", "study.");
    const auto& grid = at(study, "grid", "study.");
    analysis.study.grid = {.extent_m = get<double>(grid, "extent_m", "study.grid."),
                           .step_m = get<double>(grid, "step_m", "study.grid."),
                           .n = get<int>(grid, "n", "study.grid.")};
    if (analysis.study.grid.n < 1 || !(analysis.study.grid.step_m > 0.0)) {
      fail("study.grid", "n must be >= 1 and step_m > 0");
    }
    analysis.study.d_th_m = get<double>(study, "d_th_m", "study.");
    analysis.study.v_th_mps = get<double>(study, "v_th_mps", "study.");
    analysis.study.reference_link = study.value("reference_link", std::string("base_link"));
    const auto& directions = at(root, "directions", "");
    const int dof = static_cast<int>(analysis.joint_names.size());
    for (std::size_t k = 0; k < directions.size(); ++k) {
      analysis.directions.push_back(direction(directions[k], analysis.study.grid.n, dof,
                                              "directions[" + std::to_string(k) + "]."));
      analysis.study.directions.push_back(analysis.directions.back().direction);
    }
    return analysis;
  }

 private:
  std::string file_;
};

void progress(std::string_view line) { std::cerr << "dockplan serve: " << line << "\n"; }

planner::Analysis compute_analysis(const ServeArgs& args, const solver::KinematicChain& chain) {
  const planner::Study study = planner::load_study(args.study);
  const planner::ModelFiles files = planner::find_model_files(args.model);
  planner::AnalysisOptions options;
  options.progress = progress;
  const std::string key = planner::analysis_cache_key(files, study, options);
  std::unique_ptr<planner::AnalysisCache> cache;
  // A private scratch folder: restore() copies the cached files here, store() copies from here.
  std::filesystem::path dir;
  struct RemoveDir {
    const std::filesystem::path& dir;
    ~RemoveDir() {
      std::error_code ignored;
      if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
    }
  } remove_dir{dir};
  if (!args.cache.empty()) {
    cache = std::make_unique<planner::AnalysisCache>(args.cache);
    dir = std::filesystem::path(args.cache) / (".serve-" + std::to_string(::getpid()));
    if (cache->restore(key, dir)) {
      progress("analysis restored from the cache " + (cache->root() / key).string());
      return AnalysisReader((dir / "analysis.json").string()).read();
    }
  }
  progress("analysing study '" + study.name + "' (" + std::to_string(study.directions.size()) +
           " directions) on model " + chain.model_name());
  std::optional<solver::ClearanceModel> clearance;
  if (study.collision_checking) {
    clearance = solver::ClearanceModel::Load(chain, args.model, solver::ClearanceModel::default_srdf(args.model));
  }
  planner::Analysis analysis = planner::analyze(chain, clearance ? &*clearance : nullptr, study, options);
  analysis.model_sha256 = planner::file_sha256(files.urdf);
  if (!files.joint_limits.empty()) analysis.limits_sha256 = planner::file_sha256(files.joint_limits);
  if (cache) {
    const auto names = planner::write_analysis_files(analysis, dir);
    progress(cache->store(key, dir, names) ? "analysis cached in " + (cache->root() / key).string()
                                           : "warning: the cache could not be written");
  }
  return analysis;
}

// Signals arrive at a thread that waits for them; the DDS threads, created after this, inherit
// the blocked mask, so no handler runs inside Fast DDS.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

int serve(const ServeArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options();  // flags checked before any work
  if (!(args.max_direction_error_deg >= 0.0 && args.max_direction_error_deg <= 180.0)) {
    throw std::invalid_argument("--max-direction-error-deg = " +
                                std::to_string(args.max_direction_error_deg) + ": must be in [0, 180]");
  }
  const auto chain = solver::KinematicChain::FromUrdfFile(args.model, {});
  const planner::Analysis analysis =
      args.analysis.empty() ? compute_analysis(args, chain) : AnalysisReader(args.analysis).read();
  const std::string model_sha = planner::file_sha256(args.model);
  if (!analysis.model_sha256.empty() && analysis.model_sha256 != model_sha) {
    throw std::runtime_error("the analysis is for model " + analysis.model_name + " sha256 " +
                             analysis.model_sha256 + ", but --model " + args.model + " has sha256 " +
                             model_sha);
  }
  planner::PlanLookupOptions lookup_options;
  lookup_options.max_direction_error_rad = args.max_direction_error_deg * std::numbers::pi / 180.0;
  const planner::PlanLookup lookup(analysis, chain, lookup_options);

  sigset_t signals = block_stop_signals();
  transport::Participant participant(dds, "dockplan serve");
  std::unique_ptr<transport::PlanServer> server;
  std::unique_ptr<transport::ServiceServer<transport::PlanService>> fixed;
  if (args.fixed_reply) {
    // A bare DDS round trip for plan-bench: one reply computed now, copied to every request.
    msg::PlanRequest request;
    request.heading_rad(std::numbers::pi);
    request.offset_m({0.1, 0.0});
    auto reply = std::make_shared<msg::PlanReply>();
    transport::PlanServer::Answer(lookup, request, reply.get());
    fixed = std::make_unique<transport::ServiceServer<transport::PlanService>>(
        participant, [reply](const msg::PlanRequest&, msg::PlanReply& out) { out = *reply; });
  } else {
    server = std::make_unique<transport::PlanServer>(participant, lookup);
  }
  std::fprintf(stderr,
               "dockplan serve: serving %zu directions of study '%s' (model %s) on %s%s; "
               "SIGINT/SIGTERM stops\n",
               analysis.directions.size(), analysis.study.name.c_str(), analysis.model_name.c_str(),
               args.dds.describe().c_str(), args.fixed_reply ? " (fixed reply)" : "");
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  const std::uint64_t served = server ? server->service().served() : fixed->served();
  server.reset();
  fixed.reset();
  std::fprintf(stderr, "dockplan serve: %s: stopped after %llu requests\n",
               signal_number == SIGINT ? "SIGINT" : "SIGTERM",
               static_cast<unsigned long long>(served));
  return 0;
}

}  // namespace

Command add_serve_command(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* sub = app.add_subcommand("serve", "Answer plan requests over DDS (loopback by default)");
  sub->add_option("--model", args->model, "URDF of the arm (limits: <stem>.joint_limits.yaml)")
      ->capture_default_str();
  sub->add_option("--study", args->study, "study YAML to analyse at start")->capture_default_str();
  sub->add_option("--cache", args->cache,
                  "cache folder: reuse the analysis of the same model and study");
  sub->add_option("--analysis", args->analysis,
                  "serve this analysis.json instead of analysing --study");
  sub->add_option("--max-direction-error-deg", args->max_direction_error_deg,
                  "farthest a request may be from an analysed direction, deg")
      ->capture_default_str();
  sub->add_flag("--fixed-reply", args->fixed_reply,
                "benchmark baseline: answer every request with one precomputed reply");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return serve(*args); }};
}

}  // namespace dockplan::apps
