// SPDX-License-Identifier: Apache-2.0
#include "config_reload.hpp"

#include <regex>

#include "robstride/config/config_diff.hpp"

namespace robstrided {

namespace core = robstride::core;

namespace {

// buses[B].motors[M].limits…, .command_timeout_ms, .on_timeout, .damp_kd
bool is_live_key(const std::string& key) {
  static const std::regex live(
      R"(^buses\[[^\]]+\]\.motors\[[^\]]+\]\.(limits(\..+)?|command_timeout_ms|on_timeout|damp_kd)$)");
  return std::regex_match(key, live);
}

}  // namespace

LiveSettings live_settings(const core::MotorSettings& m) {
  return LiveSettings{m.limits, m.command_timeout_ms, m.on_timeout, m.damp_kd};
}

core::AdminRequest live_update_request(std::size_t motor, const LiveSettings& settings) {
  core::AdminRequest r;
  r.op = core::AdminOp::set_limits;
  r.motor = static_cast<std::uint8_t>(motor);
  r.limits = settings.limits;
  r.command_timeout_ms = settings.command_timeout_ms;
  r.on_timeout = settings.on_timeout;
  r.damp_kd = settings.damp_kd;
  return r;
}

ReloadPlan plan_reload(const std::string& startup_text, const std::string& fresh_text,
                       const robstride::config::DaemonConfig& running, const robstride::config::DaemonConfig& fresh,
                       const std::vector<std::vector<LiveSettings>>& applied) {
  ReloadPlan plan;
  for (const auto& key : robstride::config::changed_keys(startup_text, fresh_text)) {
    if (!is_live_key(key)) {
      plan.needs_restart.push_back(key);
    }
  }
  for (std::size_t b = 0; b < running.buses.size(); ++b) {
    const auto& bus = running.buses[b];
    for (const auto& fresh_bus : fresh.buses) {
      if (fresh_bus.name != bus.name) {
        continue;
      }
      for (std::size_t m = 0; m < bus.motors.size(); ++m) {
        for (const auto& fresh_motor : fresh_bus.motors) {
          const bool same_motor = fresh_motor.name == bus.motors[m].name && fresh_motor.id == bus.motors[m].id;
          if (same_motor && live_settings(fresh_motor) != applied.at(b).at(m)) {
            plan.updates.push_back(ReloadPlan::Update{b, m, bus.motors[m].name, live_settings(fresh_motor)});
          }
        }
      }
    }
  }
  return plan;
}

}  // namespace robstrided
