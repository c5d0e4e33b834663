// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "robstride/config/daemon_config.hpp"
#include "robstride/core/admin.hpp"

namespace robstrided {

// What a running motor can take from a reloaded configuration without a restart.
struct LiveSettings {
  robstride::core::MotorLimits limits;
  int command_timeout_ms = 100;
  robstride::core::TimeoutAction on_timeout = robstride::core::TimeoutAction::damp;
  float damp_kd = 1.0F;
  friend bool operator==(const LiveSettings&, const LiveSettings&) = default;
};

LiveSettings live_settings(const robstride::core::MotorSettings& motor);

// The set_limits request that applies `settings` to motor `motor` of a bus.
robstride::core::AdminRequest live_update_request(std::size_t motor, const LiveSettings& settings);

struct ReloadPlan {
  struct Update {
    std::size_t bus = 0;
    std::size_t motor = 0;
    std::string name;
    LiveSettings settings;
  };
  std::vector<Update> updates;             // motors whose live settings differ from what they run with
  std::vector<std::string> needs_restart;  // every other key that differs from the configuration at start
};

// Compares a reloaded configuration with the one the daemon started with (for what only a
// restart applies) and with each motor's live settings now (`applied[bus][motor]`).
ReloadPlan plan_reload(const std::string& startup_text, const std::string& fresh_text,
                       const robstride::config::DaemonConfig& running, const robstride::config::DaemonConfig& fresh,
                       const std::vector<std::vector<LiveSettings>>& applied);

}  // namespace robstrided
