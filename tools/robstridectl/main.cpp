// SPDX-License-Identifier: Apache-2.0
#include <CLI/CLI.hpp>
#include <iostream>

#include "command_line.hpp"
#include "command_suggestion.hpp"
#include "exit_codes.hpp"
#include "robstride/dds/default_config.hpp"
#include "robstride/version.hpp"

namespace {

int run(int argc, char** argv) {
  robstride::dds::default_to_installed_config();  // quietly: the daemon logs which file it uses
  CLI::App app{"robstridectl: admin and operator tool for RobStride actuators and robstrided"};
  app.require_subcommand(1);
  app.fallthrough();
  app.set_version_flag("--version", std::string(robstride::kVersion));
  app.footer(
      "Exit codes: 0 done; 1 the daemon or the motor said no (unknown motor, refused, timeout, motor error); 2 the "
      "command line is wrong (nothing was sent); 3 no daemon answered; 130 interrupted (the motor was disabled).");
  robstridectl::CommandLine command_line;
  robstridectl::define_command_line(app, command_line);
  if (argc == 1) {
    std::cout << app.help();
    return robstridectl::kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (const auto unknown = robstridectl::unknown_command(app, {argv + 1, argv + argc})) {
      std::cerr << robstridectl::unknown_command_message(*unknown);
      return robstridectl::kExitUsage;
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : robstridectl::kExitUsage;
  }
  return robstridectl::run_action(command_line);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstridectl: " << e.what() << '\n';
    return 1;
  }
}
