// SPDX-License-Identifier: Apache-2.0
#include "command_line.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <array>
#include <iostream>

#include "exit_codes.hpp"
#include "logging.hpp"
#include "robstride/cli_docs/cli_docs.hpp"
#include "robstride/dds/domain.hpp"
#include "robstride/version.hpp"

namespace robstrided {

namespace cli_docs = robstride::cli_docs;

std::variant<DaemonOptions, int> parse_command_line(int argc, char** argv) {
  CLI::App app{"robstrided: real-time control daemon for RobStride actuators"};
  DaemonOptions options;
  std::string log_level = "info";
  app.add_option("-c,--config", options.config_path,
                 "Configuration file (the packaged one, every key documented: /etc/robstrided/robstrided.yaml)")
      ->required();
  app.add_option("--domain", options.domain,
                 "DDS domain, over the configuration's dds.domain (default: $ROBSTRIDE_DOMAIN, else dds.domain)")
      ->envname(robstride::dds::kDomainVariable)
      ->check(CLI::Range(0, robstride::dds::kMaxDomain));
  app.add_flag("--check", options.check, "Validate the configuration, print each bus's budget, and exit");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")->capture_default_str();
  app.set_version_flag("--version", std::string(robstride::kVersion));
  app.footer(
      "Exit status: 0 stopped cleanly (every online motor confirmed stopped; offline ones are warned about); 1 a "
      "configuration or start-up error, said in the log; 2 the command line is wrong; 3 stopped, but some online "
      "motor did not confirm its stop; 4 a thread of the daemon ended by an exception (the log names it and what it "
      "threw), and every motor was stopped as on SIGTERM.");
  static constexpr std::array<cli_docs::ManPageEntry, 4> kManPageFiles{
      {{"/etc/robstrided/robstrided.yaml", "The configuration the service runs with; every key is documented in it."},
       {"/etc/robstrided/cyclonedds.xml", "The DDS configuration used when CYCLONEDDS_URI is unset (loopback only)."},
       {"/usr/share/robstrided/examples/",
        "Example configurations: sim.yaml (simulated motors), secure.yaml (DDS Security)."},
       {"/usr/share/doc/robstrided/", "The bring-up guide, the safety guide, the DDS interface and DDS Security."}}};
  static constexpr std::array<cli_docs::ManPageEntry, 4> kManPageExamples{
      {{"robstrided --config /etc/robstrided/robstrided.yaml --check",
        "Check the configuration and each bus's load budget, and exit; no bus is opened."},
       {"robstrided --config /usr/share/robstrided/examples/sim.yaml",
        "Run on simulated motors, no hardware; robstridectl status shows them."},
       {"systemctl enable --now robstrided", "Run as the service, now and at every boot."},
       {"systemctl reload robstrided", "Apply edited limits and timeouts to running motors (SIGHUP)."}}};
  static const cli_docs::ManPageText kManPage{
      "real-time control daemon for RobStride actuators",
      "Owns one or more SocketCAN buses (or simulated ones), runs a fixed-rate command and feedback "
      "loop for every configured motor within its configured limits, and talks to the rest of the "
      "robot only through Cyclone DDS topics: state, diagnostics and events out; setpoints and admin "
      "requests in. SIGHUP reloads the limits; SIGINT and SIGTERM stop every motor first. Runs as the "
      "systemd service robstrided.service.",
      kManPageFiles, kManPageExamples, "robstridectl(1), robstride-sim(1), robstride-web(1), systemd.service(5)"};
  cli_docs::add_man_page_flag(app, "robstrided", 8, robstride::kVersion, kManPage);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;  // --help and --version are not errors
  }
  const auto level = parse_log_level(log_level);
  if (!level) {
    std::cerr << fmt::format(
        "robstrided: --log-level {}: unknown level; use trace, debug, info, warn, error, "
        "critical or off\n",
        log_level);
    return kExitUsage;
  }
  options.log_level = *level;
  return options;
}

}  // namespace robstrided
