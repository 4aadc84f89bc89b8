// dockplan sim-montecarlo: a Monte Carlo check of the docking guarantee. Random
// paths P in the guaranteed region Q with lateral speeds up to m(P), drifting no farther than d_th
// from P while the arm servoes, must dock; just outside the
// guarantee (1.2–2 m(P)) they need not. Run for both metrics: the paper's (infinite joint
// acceleration) and the acceleration-aware one, to show which guarantee holds on an arm with
// finite acceleration. Every run is a full `dockplan sim` of the scenario with the drift crossing
// P at --drift-centre-s; the controller runs at its defaults.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/hardware/config_error.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "lab_simulation.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

struct MonteCarloArgs {
  std::string scenario;
  int runs = 20;
  std::uint64_t seed = 1;
  double drift_centre_s = 5.5;
  double window_s = 2.5;
  std::string out = "dockplan-montecarlo";
  ModelFlags model;  // --root, --tip, --package-path; the URDF is the scenario's
  DdsFlags dds;
};

struct Candidate {
  double u, v, metric;
};

// The paths of the scenario's direction in Q under one metric (the first analysed direction).
std::vector<Candidate> guaranteed_paths(const planner::Study& base, bool acceleration_aware,
                                        const solver::KinematicChain& chain, const solver::ClearanceModel* clearance) {
  planner::Study study = base;
  study.acceleration_aware = acceleration_aware;
  const planner::Analysis analysis = planner::analyze(chain, clearance, study, {});
  const auto& d = analysis.directions.front();
  const int n = static_cast<int>(d.offsets_m.size());
  std::vector<Candidate> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double m = d.metric_mps[static_cast<std::size_t>(i * n + j)];
      if (m >= study.v_th_mps) out.push_back({d.offsets_m[static_cast<std::size_t>(i)], d.offsets_m[static_cast<std::size_t>(j)], m});
    }
  }
  return out;
}

int montecarlo(const MonteCarloArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options();
  if (args.runs < 1 || args.runs > 10000) throw std::invalid_argument("--runs = " + std::to_string(args.runs) + ": must be in [1, 10000]");
  const hardware::Scenario scenario = hardware::LoadScenario(args.scenario);
  const std::filesystem::path model = scenario.model.empty() ? std::filesystem::path(default_model()) : scenario.model;
  const std::filesystem::path study_file = scenario.study.empty() ? std::filesystem::path(default_study("hitl")) : scenario.study;
  planner::Study study = planner::load_study(study_file);
  const ModelFlags flags{model.string(), args.model.root, args.model.tip, args.model.package_paths};
  const solver::ChainOptions chain_options = flags.chain_options(study.root_link, study.tip_link);
  study.root_link = chain_options.root_link;
  study.tip_link = chain_options.tip_link;
  const auto chain = solver::KinematicChain::FromUrdfFile(model, chain_options);
  std::optional<solver::ClearanceModel> clearance;
  if (study.collision_checking) clearance = flags.clearance(chain, "sim-montecarlo");
  std::filesystem::create_directories(args.out);
  std::ofstream csv(std::filesystem::path(args.out) / "montecarlo.csv");
  csv << "metric,class,u_m,v_m,metric_mps,lateral_velocity_mps,docked,phase,reason\n";
  std::mt19937_64 rng(args.seed);
  std::printf("%-20s %-28s %8s %8s\n", "metric", "class", "docked", "rate");
  for (const bool aware : {false, true}) {
    const char* metric = aware ? "acceleration-aware" : "paper (infinite acc)";
    const std::vector<Candidate> q = guaranteed_paths(study, aware, chain, clearance ? &*clearance : nullptr);
    if (q.empty()) {
      std::printf("%-20s Q is empty at v_th = %g m/s\n", metric, study.v_th_mps);
      continue;
    }
    for (const bool inside : {true, false}) {
      std::uniform_int_distribution<std::size_t> pick(0, q.size() - 1);
      std::uniform_real_distribution<double> fraction(inside ? 0.0 : 1.2, inside ? 1.0 : 2.0);
      std::bernoulli_distribution sign(0.5);
      int docked = 0, skipped = 0;
      std::map<std::string, int> failures;
      for (int r = 0; r < args.runs; ++r) {
        const Candidate& p = q[pick(rng)];
        double speed = fraction(rng) * p.metric;
        // Inside the guarantee the path also stays within d_th of P while the arm servoes
        // (drift_centre ± window): the metric promises nothing about farther paths.
        if (inside) speed = std::min(speed, study.d_th_m / args.window_s);
        const double lateral = (sign(rng) ? 1.0 : -1.0) * speed;
        SimOptions o;
        o.dds = dds;
        o.lateral_velocity_mps = lateral;
        o.drift_centre_s = args.drift_centre_s;
        o.crossing_u_m = p.u;
        o.crossing_v_m = p.v;
        o.seed_offset = static_cast<std::uint64_t>(r);
        o.root_link = args.model.root;
        o.tip_link = args.model.tip;
        o.package_paths = args.model.package_paths;
        SimSummary s;
        try {
          s = RunLabSimulation(scenario, model, study_file, o);
        } catch (const hardware::ConfigError&) {
          ++skipped;  // the drawn start lies beyond the gantry's axes: not a docking attempt
          --r;
          if (skipped > 10 * args.runs) throw std::runtime_error("too many draws start outside the gantry's axes");
          continue;
        }
        if (s.docked) {
          ++docked;
        } else {
          ++failures[s.phase + ": " + s.reason.substr(0, s.reason.find(':'))];
        }
        std::string reason = s.reason;
        for (char& c : reason) c = c == ',' ? ';' : c;
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%.3f,%.3f,%.4f,%.4f,%s,%s,%s\n", aware ? "acceleration-aware" : "paper",
                      inside ? "inside" : "outside (1.2-2 m(P))", p.u, p.v, p.metric, lateral, s.docked ? "true" : "false",
                      s.phase.c_str(), reason.c_str());
        csv << line;
        std::fprintf(stderr, "dockplan sim-montecarlo: %s", line);
      }
      std::printf("%-20s %-28s %4d/%-4d %7.1f %%  (%d draws outside the gantry redrawn)\n", metric,
                  inside ? "inside: |lateral| <= m(P)" : "outside: 1.2-2 m(P)", docked, args.runs, 100.0 * docked / args.runs,
                  skipped);
      for (const auto& [why, n] : failures) std::printf("%20s   %d x %s\n", "", n, why.c_str());
    }
  }
  std::printf("wrote %s/montecarlo.csv\n", args.out.c_str());
  return 0;
}

}  // namespace

Command add_sim_montecarlo_command(CLI::App& app) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* sub = app.add_subcommand("sim-montecarlo", "Monte Carlo check of the docking guarantee in simulation (both metrics)");
  sub->add_option("scenario", args->scenario, "scenario YAML (its direction, sensor, gantry)")->required();
  sub->add_option("--runs", args->runs, "runs per metric and class")->capture_default_str();
  sub->add_option("--seed", args->seed, "seed of the path and speed draws")->capture_default_str();
  sub->add_option("--drift-centre-s", args->drift_centre_s, "the drift crosses the drawn path this long after the start, s")
      ->capture_default_str();
  sub->add_option("--window-s", args->window_s,
                  "inside the guarantee the drift stays within d_th of P for ± this long around the crossing, s "
                  "(caps the lateral speed at d_th / window)")
      ->capture_default_str();
  sub->add_option("--out", args->out, "output folder: montecarlo.csv")->capture_default_str();
  add_model_flags(sub, &args->model, "", false);
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return montecarlo(*args); }};
}

}  // namespace dockplan::apps
