// dockplan: the command-line entry point. One subcommand a file; this file only dispatches.

#include <cctype>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "exit_codes.hpp"

namespace {

// Every flag's help starts with a capital letter, whichever file declared it.
void capitalise_help(CLI::App* sub) {
  for (CLI::Option* option : sub->get_options({})) {
    std::string text = option->get_description();
    if (!text.empty() && std::islower(static_cast<unsigned char>(text[0])) != 0) {
      text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
      option->description(text);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dockplan: docking planner for manipulator-aided AUV docking"};
  app.require_subcommand(0, 1);
  app.footer(std::string("Run 'dockplan <command> --help' for a command's options.\n\n") +
             dockplan::apps::kExitCodesHelp);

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

  for (CLI::App* sub : app.get_subcommands({})) {
    sub->footer(dockplan::apps::kExitCodesHelp);
    capitalise_help(sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a ParseError too (exit code 0); every real parse error is a usage error, whatever
    // CLI11's own code for it.
    return app.exit(e) == 0 ? dockplan::apps::kExitOk : dockplan::apps::kExitUsage;
  }
  for (const auto& command : commands) {
    if (!command.parser->parsed()) continue;
    try {
      return command.run();
    } catch (const std::exception& e) {
      std::cerr << "dockplan " << command.parser->get_name() << ": error: " << e.what() << "\n";
      return dockplan::apps::kExitError;
    }
  }
  std::cerr << app.help();
  return dockplan::apps::kExitUsage;
}
