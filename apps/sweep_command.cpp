// dockplan sweep / sweep-merge: arm-design sweeps in one process, over MPI ranks (--mpi), or as
// Slurm array shards (--shard) merged afterwards. Every way writes the same output bytes: the
// results are gathered by candidate index and written by one function (write_sweep_outputs).

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/planner/design_sweep.hpp"

namespace dockplan::apps {
namespace {

struct SweepArgs {
  std::string sweep;
  std::string out = "dockplan-sweep";
  int threads = -1;  // -1: every core in one process, 1 per rank under --mpi
  bool no_cache = false;
  bool quiet = false;
  bool mpi = false;
  bool worker = false;  // the analysis child of a dockplan-mpi rank
  std::string shard;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

planner::CandidateOptions candidate_options(const SweepArgs& args, int default_threads) {
  planner::CandidateOptions options;
  options.threads = args.threads >= 0 ? args.threads : default_threads;
  options.use_cache = !args.no_cache;
  return options;
}

void print_summary(const planner::DesignSweep& sweep, const std::vector<planner::CandidateResult>& results,
                   const std::string& out) {
  const auto best = planner::best_candidate(results, sweep.objective);
  const auto& b = results[best];
  std::cout << "sweep " << sweep.name << ": " << results.size() << (results.size() == 1 ? " candidate" : " candidates")
            << "\nbest " << planner::candidate_id(best) << ":";
  for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
    std::cout << " " << sweep.parameters[k].name << " = " << b.values[k] * sweep.parameters[k].to_file_unit;
  }
  std::cout << "\n  guaranteed offset, worst direction: " << b.inscribed_worst_m << " m (inscribed circle), "
            << b.mec_worst_m << " m (MEC); feasible paths " << b.feasible_paths << "; cost " << b.cost << "\n";
  std::cout << "Pareto front (ascending cost):";
  for (const auto k : planner::pareto_front(results, sweep.objective)) {
    std::cout << " " << planner::candidate_id(k) << " (" << results[k].cost << ", " << results[k].objective(sweep.objective)
              << " m)";
  }
  std::cout << "\nwrote " << out << "/{sweep.json, sweep.csv, sweep.svg, best/, candidates/}\n";
}

// Analyses the given candidates in this process, in order.
std::vector<planner::CandidateResult> analyse_here(const planner::DesignSweep& sweep, const std::vector<std::size_t>& which,
                                                   const SweepArgs& args, int default_threads) {
  std::vector<planner::CandidateResult> results;
  const auto options = candidate_options(args, default_threads);
  for (std::size_t k = 0; k < which.size(); ++k) {
    const auto started = Clock::now();
    results.push_back(planner::analyze_candidate(sweep, which[k], args.out, options));
    if (!args.quiet) {
      std::cerr << "sweep: [" << k + 1 << "/" << which.size() << "] " << planner::candidate_id(which[k]) << " in "
                << seconds_since(started) << " s\n";
    }
  }
  return results;
}

std::vector<std::size_t> all_candidates(const planner::DesignSweep& sweep) {
  std::vector<std::size_t> all(sweep.candidates.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return all;
}

planner::SweepShard shard_from(const std::string& text) {
  if (text != "slurm") return planner::parse_shard(text, "--shard");
  // A Slurm array task: SLURM_ARRAY_TASK_ID counts from SLURM_ARRAY_TASK_MIN (0 or 1, as the
  // --array range was written) over SLURM_ARRAY_TASK_COUNT tasks.
  auto env = [](const char* name) -> int {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') {
      throw planner::SweepError(std::string("--shard slurm: ") + name + " is not set (not inside a Slurm array job?)");
    }
    try {
      return std::stoi(v);
    } catch (const std::logic_error&) {
      throw planner::SweepError(std::string("--shard slurm: ") + name + " = " + v + ": not a whole number");
    }
  };
  const int id = env("SLURM_ARRAY_TASK_ID");
  const int count = env("SLURM_ARRAY_TASK_COUNT");
  const char* min_text = std::getenv("SLURM_ARRAY_TASK_MIN");
  const int min = (min_text != nullptr && *min_text != '\0') ? env("SLURM_ARRAY_TASK_MIN") : 1;
  return planner::parse_shard(std::to_string(id - min + 1) + "/" + std::to_string(count), "--shard slurm (task id)");
}

// The analysis side of `--mpi`: dockplan-mpi (the MPI rank) starts one of these per rank and
// talks to it over stdin/stdout, one line per message. Ipopt's sequential MUMPS exports MPI's C
// symbols (MPI_Init, MPI_Comm_rank, MPI_Finalize) as stubs, so OpenMPI and Ipopt cannot share a
// process: the rank holds MPI, this child holds Ipopt.
//   child → rank, first:  candidates N
//   rank → child:         analyze K        child → rank: the result as one line of JSON
//   rank → child:         write N, then N result lines   child → rank: the summary, then "done"
int run_worker(const planner::DesignSweep& sweep, const SweepArgs& args) {
  std::cout << "candidates " << sweep.candidates.size() << std::endl;
  const auto options = candidate_options(args, 1);
  std::string command;
  while (std::cin >> command) {
    if (command == "analyze") {
      std::size_t index = 0;
      std::cin >> index;
      if (index >= sweep.candidates.size()) throw planner::SweepError("worker: no candidate " + std::to_string(index));
      std::cout << planner::candidate_result_to_json(sweep, planner::analyze_candidate(sweep, index, args.out, options)).dump()
                << std::endl;
    } else if (command == "write") {
      std::size_t n = 0;
      std::cin >> n >> std::ws;
      std::vector<planner::CandidateResult> results;
      for (std::string line; results.size() < n && std::getline(std::cin, line);) {
        results.push_back(planner::candidate_result_from_json(sweep, nlohmann::json::parse(line), "rank message"));
      }
      planner::write_sweep_outputs(sweep, results, args.out);
      print_summary(sweep, results, args.out);
      std::cout << "done" << std::endl;
    } else {
      throw planner::SweepError("worker: unknown command '" + command + "'");
    }
  }
  return 0;
}

// `dockplan sweep --mpi` becomes dockplan-mpi (beside this executable) in the same process, so
// that mpirun's rank is the process that calls MPI_Init.
[[noreturn]] void exec_mpi(const SweepArgs& args) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const auto mpi = self.parent_path() / "dockplan-mpi";
  std::vector<std::string> argv{mpi.string(), args.sweep, "--out", args.out, "--worker", self.string()};
  if (args.threads >= 0) argv.insert(argv.end(), {"--threads", std::to_string(args.threads)});
  if (args.no_cache) argv.push_back("--no-cache");
  if (args.quiet) argv.push_back("--quiet");
  std::vector<char*> c_argv;
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  execv(c_argv[0], c_argv.data());
  throw planner::SweepError("--mpi: cannot run " + mpi.string() + " (" + std::strerror(errno) +
                            "): this dockplan was built without MPI (install libopenmpi-dev and rebuild)");
}

int run_sweep(const SweepArgs& args) {
  if ((args.mpi || args.worker) && !args.shard.empty()) throw planner::SweepError("--mpi and --shard: choose one way to share the work");
  // Load and check everything before any work: a bad parameter path fails here, by name.
  const planner::DesignSweep sweep = planner::load_sweep(args.sweep);
  if (args.worker) return run_worker(sweep, args);
  if (args.mpi) exec_mpi(args);
  if (!args.shard.empty()) {
    const auto shard = shard_from(args.shard);
    const auto mine = planner::shard_candidates(sweep, shard);
    if (!args.quiet) {
      std::cerr << "sweep: shard " << shard.k << "/" << shard.n << ": " << mine.size() << " of " << sweep.candidates.size()
                << " candidates\n";
    }
    planner::write_shard(sweep, shard, analyse_here(sweep, mine, args, 0), args.out);
    std::cout << "wrote " << args.out << "/shards/" << planner::shard_file_name(shard)
              << "; when every shard has finished: dockplan sweep-merge " << args.out << "\n";
    return 0;
  }
  if (!args.quiet) std::cerr << "sweep: " << sweep.candidates.size() << " candidates\n";
  const auto results = analyse_here(sweep, all_candidates(sweep), args, 0);
  planner::write_sweep_outputs(sweep, results, args.out);
  print_summary(sweep, results, args.out);
  return 0;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Arm-design sweep: candidates of a base model analysed with a study, Pareto front and best design");
  sub->add_option("sweep", args->sweep, "Sweep YAML (models/sweeps/)")->required();
  sub->add_option("--out", args->out, "Output folder")->capture_default_str();
  sub->add_option("--threads", args->threads,
                  "Analysis threads per process (default: every core; 1 per rank with --mpi)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-cache", args->no_cache, "Recompute analyses even when cached");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  sub->add_flag("--mpi", args->mpi, "Share candidates over the ranks of mpirun (rank 0 writes the outputs)");
  sub->add_flag("--worker", args->worker, "(internal: the analysis process of a dockplan-mpi rank)")->group("");
  sub->add_option("--shard", args->shard,
                  "K/N: analyse only shard K of N into OUT/shards/ (slurm: from SLURM_ARRAY_TASK_ID); then sweep-merge");
  return {sub, [args]() { return run_sweep(*args); }};
}

Command add_sweep_merge_command(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "sweep-merge", "Merge a sharded sweep's OUT/shards/ into the outputs an unsharded run writes");
  sub->add_option("out", *out, "The sweep's output folder (--out of every shard)")->required();
  return {sub, [out]() {
            const auto [sweep, results] = planner::merge_shards(*out);
            planner::write_sweep_outputs(sweep, results, *out);
            print_summary(sweep, results, *out);
            return 0;
          }};
}

}  // namespace dockplan::apps
