#pragma once
// One `dockplan` subcommand: its CLI11 parser and what runs when it was chosen.

#include <functional>

#include <CLI/CLI.hpp>

namespace dockplan::apps {

/// A subcommand registered on the top-level app. run() returns the process exit code; it may
/// throw, and main() turns the exception into a one-line error and exit code 1.
struct Command {
  CLI::App* parser = nullptr;
  std::function<int()> run;
};

Command add_model_command(CLI::App& app);
Command add_serve_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_plan_bench_command(CLI::App& app);
Command add_motion_command(CLI::App& app);
Command add_motion_bench_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_ik_command(CLI::App& app);
Command add_ik_bench_command(CLI::App& app);
Command add_command_command(CLI::App& app);
Command add_servo_bench_command(CLI::App& app);
Command add_vehicle_command(CLI::App& app);
Command add_bridge_command(CLI::App& app);
Command add_sim_command(CLI::App& app);
Command add_sim_sweep_command(CLI::App& app);
Command add_sim_montecarlo_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_sweep_merge_command(CLI::App& app);

}  // namespace dockplan::apps
