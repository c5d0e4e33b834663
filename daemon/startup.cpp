// SPDX-License-Identifier: Apache-2.0
#include "startup.hpp"

#include <fmt/format.h>

#include <exception>
#include <iostream>

#include "robstride/config/yaml_reader.hpp"
#include "robstride/security/keystore.hpp"

namespace robstrided {

using namespace robstride;

std::optional<Startup> load_startup(const std::string& path, std::optional<int> domain) {
  Startup startup;
  try {
    startup.text = config::read_text_file(path, "configuration");
    startup.config = config::parse_daemon_config(startup.text, path);
  } catch (const config::ConfigError& e) {
    std::cerr << "robstrided: " << e.what() << '\n';
    return std::nullopt;
  }
  if (domain) {
    if (startup.config.dds.security.enabled && *domain > config::kMaxSecuredDomain) {
      std::cerr << fmt::format(
          "robstrided: --domain (or ROBSTRIDE_DOMAIN) {}: with dds.security on, the domain is from 0 to {} (the "
          "keystore's range)\n",
          *domain, config::kMaxSecuredDomain);
      return std::nullopt;
    }
    startup.config.dds.domain = *domain;
  }
  const config::DaemonConfig& config = startup.config;
  auto& identity = startup.identity;
  if (config.dds.security.enabled) {
    try {
      identity = security::load_identity(config.dds.security.keystore, config.dds.security.identity);
    } catch (const std::exception& e) {
      std::cerr << "robstrided: dds.security: " << e.what() << '\n';
      return std::nullopt;
    }
    if (identity->role != dds::Role::daemon) {
      std::cerr << fmt::format(
          "robstrided: dds.security.identity {} has role {}, not daemon; use the identity "
          "robstridectl security init made ({})\n",
          identity->name, dds::role_name(identity->role), security::kDaemonIdentity);
      return std::nullopt;
    }
  }
  return startup;
}

void print_check(const Startup& startup, const std::string& path) {
  const config::DaemonConfig& config = startup.config;
  fmt::print("{}: valid; {} bus(es)\n", path, config.buses.size());
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    const auto& bus = config.buses[i];
    fmt::print("\nbus {} on {} (host id 0x{:02X}), schedule {}, {} motor(s):\n", bus.name, bus.interface, bus.host_id,
               core::schedule_plan_name(bus.schedule), bus.motors.size());
    for (const auto& m : bus.motors) {
      const std::string trigger =
          m.trigger == core::Trigger::setpoint ? fmt::format("  on setpoints, polled at {:.0f} Hz", m.min_rate_hz) : "";
      fmt::print("  {:<16} id {:>3}  {:<9} {:>6.0f} Hz  mode {:<8} timeout {} ms -> {}{}{}\n", m.name, m.id,
                 protocol::model_name(m.spec.model), m.rate_hz, core::control_mode_name(m.mode), m.command_timeout_ms,
                 core::timeout_action_name(m.on_timeout), trigger, m.enable_on_start ? "  enabled at start" : "");
    }
    fmt::print("{}\n", config.budgets[i].arithmetic);
  }
  const auto& identity = startup.identity;
  fmt::print("\nDDS domain {}, topics {}*\n", config.dds.domain, config.dds.topic_prefix);
  fmt::print("DDS Security: {}\n",
             identity ? fmt::format("on, identity {} of keystore {}, valid until {} UTC; its six files check out",
                                    identity->name, config.dds.security.keystore, identity->not_after)
                      : std::string("off (every process on the domain may command; "
                                    "/usr/share/doc/robstrided/security.md)"));
}

}  // namespace robstrided
