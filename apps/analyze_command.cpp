// dockplan analyze: the dockability analysis of a study on a model, written to a folder
// (analysis.json, summary.txt, SVG figures), cached by content hash.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/cached_analysis.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

struct AnalyzeArgs {
  ModelFlags model;
  std::string study = default_study("quick");
  std::string out = "dockplan-out";
  int threads = 0;
  double seed_spacing_m = planner::PoseSearch{}.seed_spacing_m;
  bool no_cache = false;
  bool quiet = false;
};

int run_analyze(const AnalyzeArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  planner::Study study = planner::load_study(args.study);
  // The chain's links enter the study (and so the cache key) whether a flag or the study named them.
  const solver::ChainOptions chain_options = args.model.chain_options(study.root_link, study.tip_link);
  study.root_link = chain_options.root_link;
  study.tip_link = chain_options.tip_link;
  planner::ModelFiles files = planner::find_model_files(args.model.model);
  for (const auto& dir : args.model.package_paths) files.package_paths.emplace_back(dir);
  planner::AnalysisOptions options;
  options.threads = args.threads;
  options.search.seed_spacing_m = args.seed_spacing_m;
  if (!args.quiet) options.progress = [](std::string_view line) { std::cerr << "analyze: " << line << "\n"; };

  const planner::AnalysisCache cache;
  const auto chain = solver::KinematicChain::FromUrdfFile(files.urdf, chain_options);
  planner::CachedAnalysisOutcome outcome;
  planner::analyze_cached(chain, files, study, options, args.no_cache ? nullptr : &cache, args.out, &outcome);
  for (const auto& line : outcome.clearance_warnings) std::cerr << "dockplan analyze: warning: " << line << "\n";
  if (outcome.restored) {
    std::cerr << "analyze: reused the cached result " << outcome.key.substr(0, 16) << " from " << cache.root().string()
              << " (--no-cache recomputes)\n";
  } else {
    if (!outcome.rejected_entry.empty()) {
      std::cerr << "analyze: warning: the cached result could not be used (" << outcome.rejected_entry
                << "); recomputed\n";
    }
    if (!args.no_cache && !outcome.stored) {
      std::cerr << "analyze: warning: could not store the result in the cache " << cache.root().string() << "\n";
    }
  }
  std::ifstream summary(std::filesystem::path(args.out) / "summary.txt");
  std::cout << summary.rdbuf();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "\nwrote " << args.out << "/{analysis.json, summary.txt, dockability.svg, direction_*.svg} in "
            << seconds << " s\n";
  return 0;
}

}  // namespace

Command add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = app.add_subcommand(
      "analyze", "Dockability analysis of a study: metric, regions, optimal approach paths, figures");
  add_model_flags(sub, &args->model, "URDF file (limits and SRDF beside it)");
  sub->add_option("--study", args->study, "Study YAML")->capture_default_str();
  sub->add_option("--out", args->out, "Output folder")->capture_default_str();
  sub->add_option("--threads", args->threads, "Worker threads (0: every core); the result does not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--seed-spacing", args->seed_spacing_m,
                  "Spacing (m) of the paths solved by multi-start; the others follow by continuation")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--no-cache", args->no_cache, "Recompute even when a cached result exists");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  return {sub, [args]() { return run_analyze(*args); }};
}

}  // namespace dockplan::apps
