// dockplan sim-montecarlo: a Monte Carlo check of the docking guarantee. Random paths P in the
// guaranteed region Q with lateral speeds up to m(P), for which every path the vehicle drifts over
// while the arm servoes stays in Q and within d_th of P (with margins for the navigation's noise,
// see Guarantee), must dock; just outside the guarantee (1.2–2 m(P)) they need not. Run for both
// metrics: the paper's (infinite joint acceleration) and the acceleration-aware one, to show which
// guarantee holds on an arm with finite acceleration. Every run is a full `dockplan sim` of the
// scenario with the drift crossing P in the middle of the servoing window; the controller runs at
// its defaults.

#include <algorithm>
#include <chrono>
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
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/docking/path_prediction.hpp"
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
  int outside_runs = -1;
  int paper_runs = -1;
  std::uint64_t seed = 1;
  double noise_sigmas = 2.0;
  std::string out = "dockplan-montecarlo";
  ModelFlags model;  // --root, --tip, --package-path; the URDF is the scenario's
  DdsFlags dds;
};

struct Candidate {
  double u, v, metric;
};

// The paths of the scenario's direction in Q under one metric (the first analysed direction).
std::vector<Candidate> guaranteed_paths(const planner::Analysis& analysis) {
  const auto& d = analysis.directions.front();
  const int n = static_cast<int>(d.offsets_m.size());
  std::vector<Candidate> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(i * n + j);
      if (d.guaranteed.label[k] >= 0) {
        out.push_back({d.offsets_m[static_cast<std::size_t>(i)], d.offsets_m[static_cast<std::size_t>(j)], d.metric_mps[k]});
      }
    }
  }
  return out;
}

// What the guarantee promises, as the controller judges it, and the margins for the navigation's
// noise: while the arm servoes (window_s around the crossing of P) every path the vehicle is on
// lies in Q, also position_margin_m away in u and v (the controller judges Q on the estimated
// path), the lateral speed is at most (1 − the controller's margin)·m of each of those paths less
// speed_margin_mps (it judges the estimated speed), and the vehicle stays within d_th of P.
struct Guarantee {
  double window_start_s = 0.0, window_end_s = 0.0;  // servoing, from a nominal run
  double crossing_s = 0.0;                          // the drift crosses P here (the window's middle)
  double position_margin_m = 0.0;
  double speed_margin_mps = 0.0;
  double lateral_speed_margin = 0.1;  // the controller's (ControllerOptions)
  double d_th_m = 0.0;
};

// The largest lateral speed along h, m/s, for which the drift through P stays inside the guarantee
// (negative: none, P itself fails); sign: direction of the drift.
bool inside_guarantee(const planner::DirectionAnalysis& d, const Guarantee& g, double u_p, double v_p, double speed,
                      std::string* why) {
  const auto in_q = [&](double u, double v, double* m) {
    const planner::docking::GridPathAssessment a = planner::docking::assess_grid_path(d, u, v);
    *m = std::min(*m, a.metric_mps);
    return a.in_guaranteed_region;
  };
  const double half = std::max(g.crossing_s - g.window_start_s, g.window_end_s - g.crossing_s);
  if (std::abs(speed) * half > g.d_th_m) {
    *why = "drifts beyond d_th of P while servoing";
    return false;
  }
  const double e = g.position_margin_m;
  for (double t = g.window_start_s; t <= g.window_end_s + 1e-9; t += 0.02) {
    const double u = u_p + speed * (t - g.crossing_s);
    double m = 1e300;
    const bool ok = in_q(u, v_p, &m) && in_q(u - e, v_p, &m) && in_q(u + e, v_p, &m) && in_q(u, v_p - e, &m) &&
                    in_q(u, v_p + e, &m);
    if (!ok) {
      *why = "leaves Q (less the position margin) while servoing";
      return false;
    }
    if (std::abs(speed) > (1.0 - g.lateral_speed_margin) * m - g.speed_margin_mps) {
      *why = "faster than (1 - margin) m(P) less the speed margin on a path it crosses";
      return false;
    }
  }
  return true;
}

// When the drift through (u, v) at crossing_s starts, s: at 0 when the mock-up can start where
// that puts it, else the earliest time (in 0.1 s steps) from which the drift starts within the
// gantry's axes (the mock-up holds its offset until then; a fast drift begun at t = 0 would start
// metres away); NaN when not even the crossing itself fits.
double drift_start_within_gantry(hardware::Scenario s, const Eigen::Vector3d& ref, double u, double v,
                                 double lateral, double crossing_s) {
  s.reference_point_m = ref;
  s.path.lateral_velocity_mps = lateral;
  s.path.start_offset_m.y() = v;
  for (int k = 0; k * 0.1 <= crossing_s + 1e-9; ++k) {
    s.path.drift_start_s = k * 0.1;
    s.path.start_offset_m.x() = u - lateral * (crossing_s - s.path.drift_start_s);
    try {
      hardware::Validate(s);
      return s.path.drift_start_s;
    } catch (const hardware::ConfigError&) {
      // starts beyond an axis: later
    }
  }
  return std::nan("");
}

// Wilson score interval's lower end at 95 % for k successes in n.
double wilson_lower(int k, int n) {
  if (n == 0) return 0.0;
  const double z = 1.959964, p = static_cast<double>(k) / n, z2 = z * z / n;
  return (p + z2 / 2 - z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n))) / (1 + z2);
}

int montecarlo(const MonteCarloArgs& args) {
  const transport::ParticipantOptions dds = args.dds.options();
  if (args.runs < 1 || args.runs > 10000) throw std::invalid_argument("--runs = " + std::to_string(args.runs) + ": must be in [1, 10000]");
  const int outside_runs = args.outside_runs < 0 ? args.runs : args.outside_runs;
  if (args.paper_runs > 10000) throw std::invalid_argument("--paper-runs = " + std::to_string(args.paper_runs) + ": must be in [0, 10000]");
  if (outside_runs > 10000) throw std::invalid_argument("--outside-runs = " + std::to_string(outside_runs) + ": must be in [0, 10000]");
  if (!(args.noise_sigmas >= 0.0 && args.noise_sigmas <= 10.0)) {
    throw std::invalid_argument("--noise-sigmas = " + std::to_string(args.noise_sigmas) + ": must be in [0, 10]");
  }
  const auto wall0 = std::chrono::steady_clock::now();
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
  const auto analyse = [&](bool aware) {
    planner::Study s = study;
    s.acceleration_aware = aware;
    auto a = std::make_shared<planner::Analysis>(planner::analyze(chain, clearance ? &*clearance : nullptr, s, {}));
    a->model_sha256 = planner::file_sha256(model);
    return a;
  };
  // The controller always runs on the metric that holds on the arm (it re-scores any other).
  const std::shared_ptr<const planner::Analysis> aware = analyse(true);
  const std::shared_ptr<const planner::Analysis> paper = analyse(false);

  // The servoing window, from a run of the scenario as it is.
  Guarantee g;
  {
    SimOptions o;
    o.dds = dds;
    o.analysis = aware;
    const SimSummary nominal = RunLabSimulation(scenario, model, study_file, o);
    if (!nominal.docked) throw std::runtime_error("the scenario as it is does not dock (" + nominal.reason + "): no servoing window");
    g.window_start_s = -1.0;
    for (const SimLogRow& row : nominal.log) {
      if (g.window_start_s < 0.0 && row.phase == static_cast<int>(planner::docking::Phase::kServoing)) g.window_start_s = row.t_s;
    }
    g.window_end_s = nominal.simulated_s;
  }
  // Capture comes when the vehicle reaches the docking pose's grasp point, whose along-path
  // position differs from path to path: the window ends later by the spread of the analysed poses'
  // s over Q (the vehicle must stay inside the guarantee while the gripper closes, too).
  {
    const planner::DirectionAnalysis& d = aware->directions.front();
    double s_min = 1e300, s_max = -1e300;
    for (std::size_t k = 0; k < d.best_pose.size(); ++k) {
      if (d.guaranteed.label[k] < 0 || d.best_pose[k] < 0) continue;
      const double s = d.poses[static_cast<std::size_t>(d.best_pose[k])].s_m;
      s_min = std::min(s_min, s);
      s_max = std::max(s_max, s);
    }
    if (s_max > s_min) g.window_end_s += (s_max - s_min) / scenario.path.approach_speed_mps;
  }
  g.crossing_s = 0.5 * (g.window_start_s + g.window_end_s);
  // Every run lasts until the latest capture over Q, and a second more.
  hardware::Scenario run_scenario = scenario;
  run_scenario.duration_s = std::max(scenario.duration_s, g.window_end_s + 1.0);
  g.d_th_m = study.d_th_m;
  g.lateral_speed_margin = planner::docking::ControllerOptions{}.lateral_speed_margin;
  // One fix's noise near the grasp point: range noise along, bearing noise × range across.
  const double range = (scenario.reference_point_m.value_or(chain.X_R_fixed(study.reference_link).translation()) -
                        scenario.sensor.position_m).norm();
  const double fix_sigma = std::hypot(scenario.sensor.range_noise_m, std::max(range, 0.5) * scenario.sensor.bearing_noise_rad);
  g.position_margin_m = args.noise_sigmas * fix_sigma;
  g.speed_margin_mps = args.noise_sigmas * (scenario.sensor.mode == hardware::SensorConfig::Mode::kDvlIns
                                                ? scenario.sensor.velocity_noise_mps
                                                : fix_sigma * scenario.sensor.rate_hz);
  const Eigen::Vector3d ref = scenario.reference_point_m.value_or(chain.X_R_fixed(study.reference_link).translation());
  std::printf("runs last %.1f s; servoing window %.2f-%.2f s (the drift crosses P at %.2f s); margins for the navigation's noise (%.1f sigma): "
              "position %.3f m, lateral speed %.3f m/s; controller margin %.0f %% of m(P); d_th %.3f m\n",
              run_scenario.duration_s, g.window_start_s, g.window_end_s, g.crossing_s, args.noise_sigmas, g.position_margin_m, g.speed_margin_mps,
              100.0 * g.lateral_speed_margin, g.d_th_m);

  std::filesystem::create_directories(args.out);
  std::ofstream csv(std::filesystem::path(args.out) / "montecarlo.csv");
  csv << "metric,class,u_m,v_m,metric_mps,lateral_velocity_mps,drift_start_s,docked,phase,tracking_mae_m,true_error_mae_m,reason\n";
  std::mt19937_64 rng(args.seed);
  std::printf("%-20s %-40s %10s %8s %16s\n", "metric", "class", "docked", "rate", "95 % lower bound");
  int total_runs = 0;
  // The metric the controller runs on first: its figures matter most when a run is cut short.
  for (const bool is_aware : {true, false}) {
    const char* metric = is_aware ? "acceleration-aware" : "paper (infinite acc)";
    const planner::Analysis& analysis = is_aware ? *aware : *paper;
    const std::vector<Candidate> q = guaranteed_paths(analysis);
    if (q.empty()) {
      std::printf("%-20s Q is empty at v_th = %g m/s\n", metric, study.v_th_mps);
      continue;
    }
    for (const bool inside : {true, false}) {
      const int runs = !inside ? outside_runs : is_aware || args.paper_runs < 0 ? args.runs : args.paper_runs;
      std::uniform_int_distribution<std::size_t> pick(0, q.size() - 1);
      std::uniform_real_distribution<double> fraction(inside ? 0.0 : 1.2, inside ? 1.0 : 2.0);
      std::bernoulli_distribution sign(0.5);
      int docked = 0, redrawn = 0, gantry = 0, too_fast = 0, ran = 0;
      bool gave_up = false;
      std::map<std::string, int> failures, rejections;
      for (int r = 0; r < runs; ++r) {
        const Candidate& p = q[pick(rng)];
        const double lateral = (sign(rng) ? 1.0 : -1.0) * fraction(rng) * p.metric;
        std::string why;
        if (inside && !inside_guarantee(analysis.directions.front(), g, p.u, p.v, lateral, &why)) {
          ++rejections[why];
          if (++redrawn > 1000 * args.runs) throw std::runtime_error("the guarantee's conditions reject every draw");
          --r;
          continue;
        }
        // The gantry drives the mock-up: a drift faster than its axes move, or one that cannot
        // start within them, is not a docking attempt.
        const double drift_start = drift_start_within_gantry(run_scenario, ref, p.u, p.v, lateral, g.crossing_s);
        if (std::abs(lateral) > scenario.gantry.max_velocity_mps || std::isnan(drift_start)) {
          ++(std::isnan(drift_start) ? gantry : too_fast);
          --r;
          if (gantry + too_fast > 100 * std::max(runs, 10)) {
            gave_up = true;  // the geometry does not allow this class: say how far it got
            break;
          }
          continue;
        }
        SimOptions o;
        o.dds = dds;
        o.analysis = aware;
        o.lateral_velocity_mps = lateral;
        o.drift_start_s = drift_start;
        o.drift_centre_s = g.crossing_s;
        o.crossing_u_m = p.u;
        o.crossing_v_m = p.v;
        o.seed_offset = static_cast<std::uint64_t>(total_runs + r);
        o.root_link = args.model.root;
        o.tip_link = args.model.tip;
        o.package_paths = args.model.package_paths;
        SimSummary s;
        try {
          s = RunLabSimulation(run_scenario, model, study_file, o);
        } catch (const hardware::ConfigError& e) {
          throw std::runtime_error(std::string("a draw the gantry was checked for was refused: ") + e.what());
        }
        ++ran;
        if (s.docked) {
          ++docked;
        } else {
          ++failures[s.phase + ": " + s.reason.substr(0, s.reason.find(':'))];
          // The failed run's log, summary and plot, to explain it.
          const std::string name = std::string(is_aware ? "aware" : "paper") + (inside ? "-inside-" : "-outside-") +
                                   std::to_string(r);
          WriteSimOutputs(s, std::filesystem::path(args.out) / "failures" / name);
        }
        std::string reason = s.reason;
        for (char& c : reason) c = c == ',' ? ';' : c;
        char line[768];
        std::snprintf(line, sizeof line, "%s,%s,%.3f,%.3f,%.4f,%.4f,%.1f,%s,%s,%.6f,%.6f,%s\n", is_aware ? "acceleration-aware" : "paper",
                      inside ? "inside" : "outside (1.2-2 m(P))", p.u, p.v, p.metric, lateral, drift_start, s.docked ? "true" : "false",
                      s.phase.c_str(), s.tracking_mae_m, s.path_error_mae_m, reason.c_str());
        csv << line;
        std::fprintf(stderr, "dockplan sim-montecarlo: %s", line);
      }
      total_runs += ran;
      if (runs == 0) continue;
      std::printf("%-20s %-40s %5d/%-5d %7.1f %% %14.1f %%\n", metric,
                  inside ? "inside the guarantee (with the margins)" : "outside: 1.2-2 m(P)", docked, ran,
                  ran > 0 ? 100.0 * docked / ran : 0.0, 100.0 * wilson_lower(docked, ran));
      if (gave_up) {
        std::printf("%20s   stopped after %d of %d runs: %d draws could not be driven by the gantry\n", "", ran,
                    runs, gantry + too_fast);
      }
      for (const auto& [why, n] : failures) std::printf("%20s   not docked: %d x %s\n", "", n, why.c_str());
      for (const auto& [why, n] : rejections) std::printf("%20s   redrawn: %d x %s\n", "", n, why.c_str());
      if (too_fast > 0) {
        std::printf("%20s   redrawn: %d x faster than the gantry's axes move (%.2f m/s)\n", "", too_fast,
                    scenario.gantry.max_velocity_mps);
      }
      if (gantry > 0) std::printf("%20s   redrawn: %d x cannot start within the gantry's axes\n", "", gantry);
    }
  }
  std::printf("%d runs in %.1f s wall; wrote %s/montecarlo.csv\n", total_runs,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), args.out.c_str());
  return 0;
}

}  // namespace

Command add_sim_montecarlo_command(CLI::App& app) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* sub = app.add_subcommand("sim-montecarlo", "Monte Carlo check of the docking guarantee in simulation (both metrics)");
  sub->add_option("scenario", args->scenario, "scenario YAML (its direction, sensor, gantry)")->required();
  sub->add_option("--runs", args->runs, "runs per metric and class")->capture_default_str();
  sub->add_option("--seed", args->seed, "seed of the path and speed draws")->capture_default_str();
  sub->add_option("--outside-runs", args->outside_runs, "runs per metric outside the guarantee (default: --runs)");
  sub->add_option("--paper-runs", args->paper_runs,
                  "runs inside the guarantee of the paper's metric (default: --runs)");
  sub->add_option("--noise-sigmas", args->noise_sigmas,
                  "margins for the navigation's noise inside the guarantee, in standard deviations of one fix")
      ->capture_default_str();
  sub->add_option("--out", args->out, "output folder: montecarlo.csv")->capture_default_str();
  add_model_flags(sub, &args->model, "", false);
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return montecarlo(*args); }};
}

}  // namespace dockplan::apps
