// dockplan: the command-line entry point. One subcommand a file; this file only dispatches.

#include <exception>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dockplan: docking planner for manipulator-aided AUV docking"};
  app.require_subcommand(0, 1);
  app.footer("Run 'dockplan <command> --help' for a command's options.");

  std::vector<dockplan::apps::Command> commands{
      dockplan::apps::add_model_command(app),
      dockplan::apps::add_serve_command(app),
      dockplan::apps::add_plan_command(app),
      dockplan::apps::add_plan_bench_command(app),
      dockplan::apps::add_motion_command(app),
      dockplan::apps::add_motion_bench_command(app),
      dockplan::apps::add_analyze_command(app),
      dockplan::apps::add_ik_command(app),
      dockplan::apps::add_ik_bench_command(app),
      dockplan::apps::add_command_command(app),
      dockplan::apps::add_servo_bench_command(app),
      dockplan::apps::add_vehicle_command(app),
      dockplan::apps::add_bridge_command(app),
      dockplan::apps::add_sim_command(app),
      dockplan::apps::add_sim_sweep_command(app),
      dockplan::apps::add_sim_montecarlo_command(app),
      dockplan::apps::add_sweep_command(app),
      dockplan::apps::add_sweep_merge_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (const auto& command : commands) {
    if (!command.parser->parsed()) continue;
    try {
      return command.run();
    } catch (const std::exception& e) {
      std::cerr << "dockplan " << command.parser->get_name() << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cout << app.help();
  return 1;
}
