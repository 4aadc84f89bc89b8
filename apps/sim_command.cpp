// dockplan sim: a simulated lab docking (the paper's basin test, Section V) in one process on
// loopback DDS: the planner with the docking controller, the arm's bridge with the simulated arm,
// the gantry with its scenario, the acoustic sensor, and an operator who sends START. Runs until
// DOCKED, FALLBACK or the scenario's time limit; writes log.csv, summary.json and tracking.svg.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "dds_options.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "lab_simulation.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

struct SimArgs {
  std::string scenario;
  std::string out = "dockplan-sim";
  bool json = false;
  std::string realtime = "off";
  ModelFlags model = ModelFlags::defaulting_to((models_dir() / "hitl_4dof.urdf").string());
  std::string study = default_study("hitl");
  std::string arm_config;
  std::string preset;
  double rate_hz = 100.0;
  double bridge_rate_hz = 100.0;
  double watchdog_s = 0.0;
  bool zero_order_hold = false;
  std::string prediction = "velocity";
  bool no_delay_compensation = false;
  double prediction_filter_s = -1.0;
  DdsFlags dds;
};

int sim(const SimArgs& args) {
  SimOptions options;
  options.dds = args.dds.options();
  if (args.realtime != "on" && args.realtime != "off") {
    throw std::invalid_argument("--realtime = " + args.realtime + ": must be on or off");
  }
  options.realtime = args.realtime == "on";
  options.arm_config = args.arm_config;
  options.preset = args.preset;
  options.control_rate_hz = args.rate_hz;
  options.bridge_rate_hz = args.bridge_rate_hz;
  options.watchdog_s = args.watchdog_s;
  options.zero_order_hold = args.zero_order_hold;
  if (args.prediction != "velocity" && args.prediction != "position-only") {
    throw std::invalid_argument("--prediction = " + args.prediction + ": must be velocity or position-only");
  }
  options.position_only_prediction = args.prediction == "position-only";
  options.delay_compensation = !args.no_delay_compensation;
  if (args.prediction_filter_s >= 0.0) options.prediction_filter_s = args.prediction_filter_s;
  const hardware::Scenario scenario = hardware::LoadScenario(args.scenario);
  options.root_link = args.model.root;
  options.tip_link = args.model.tip;
  options.package_paths = args.model.package_paths;
  const SimSummary summary = RunLabSimulation(scenario, args.model.model, args.study, options);
  WriteSimOutputs(summary, args.out);
  if (args.json) {
    std::cout << SummaryJson(summary) << "\n";
  } else {
    std::printf("dockplan sim %s: %s (%s)\n", summary.scenario.c_str(), summary.docked ? "DOCKED" : summary.phase.c_str(),
                summary.reason.c_str());
    std::printf("  tracking error MAE %.1f mm, max %.1f mm; true error (TCP to the true docking point) MAE %.1f mm\n", 1000.0 * summary.tracking_mae_m,
                1000.0 * summary.tracking_max_m, 1000.0 * summary.path_error_mae_m);
    if (summary.docked) std::printf("  time to capture %.2f s after START\n", summary.time_to_capture_s);
    std::printf("  limit violations %llu; sensor fixes %llu (dropouts %llu, outliers %llu)\n",
                static_cast<unsigned long long>(summary.limit_violations), static_cast<unsigned long long>(summary.fixes),
                static_cast<unsigned long long>(summary.dropouts), static_cast<unsigned long long>(summary.outliers));
    const double simulated = std::max(summary.simulated_s, 1e-9);
    std::printf("  %.2f simulated s in %.2f s wall, the loop %.2f s: %.3f s wall and %.3f s CPU per simulated s "
                "(controller %g Hz, bridges %g Hz, realtime %s)\n",
                summary.simulated_s, summary.wall_s, summary.wall_loop_s, summary.wall_loop_s / simulated,
                summary.cpu_loop_s / simulated, summary.control_rate_hz, summary.bridge_rate_hz, args.realtime.c_str());
    std::printf("wrote %s/{log.csv, summary.json, tracking.svg}\n", args.out.c_str());
  }
  return summary.docked ? 0 : 3;
}

}  // namespace

Command add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* sub = app.add_subcommand("sim", "Simulated lab docking: planner, bridge, simulated arm, gantry and sensor on loopback DDS");
  sub->add_option("scenario", args->scenario, "scenario YAML (models/scenarios/)")->required();
  sub->add_option("--out", args->out, "output folder: log.csv, summary.json, tracking.svg")->capture_default_str();
  sub->add_flag("--json", args->json, "print summary.json on stdout");
  sub->add_option("--realtime", args->realtime, "Clock: on keeps wall time (HITL), off runs as fast as DDS allows")
      ->capture_default_str();
  add_model_flags(sub, &args->model, "URDF when the scenario names none");
  sub->add_option("--study", args->study, "study when the scenario names none")->capture_default_str();
  sub->add_option("--arm-config", args->arm_config, "simulated-arm file (default: models/hitl_4dof.pid.yaml)");
  sub->add_option("--preset", args->preset, "PID preset (default: the arm file's)");
  sub->add_option("--rate", args->rate_hz, "controller tick rate, Hz")->capture_default_str();
  sub->add_option("--bridge-rate", args->bridge_rate_hz, "bridge cycle rate, Hz (a multiple of --rate)")
      ->capture_default_str();
  sub->add_option("--watchdog", args->watchdog_s, "bridge watchdog, s (0: max(0.1, 2.5 control periods))")
      ->capture_default_str();
  sub->add_flag("--zero-order-hold", args->zero_order_hold, "the bridge holds positions between setpoints");
  sub->add_option("--prediction", args->prediction,
                  "velocity: the drift carries the predicted path to capture; position-only: the current path")
      ->capture_default_str();
  sub->add_flag("--no-delay-compensation", args->no_delay_compensation,
                "use the estimate at its newest fix, without the measured latency");
  sub->add_option("--prediction-filter", args->prediction_filter_s,
                  "low-pass time constant on the predicted path, s (default: the controller's)");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return sim(*args); }};
}

}  // namespace dockplan::apps
