// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>

#include "robstride/config/daemon_config.hpp"
#include "robstride/security/identity.hpp"

namespace robstrided {

// What the daemon starts from: the configuration as read (SIGHUP compares against its text) and,
// on a secured domain, the daemon's own identity.
struct Startup {
  robstride::config::DaemonConfig config;
  std::string text;
  std::optional<robstride::security::Identity> identity;
};

// Reads and checks the configuration at `path` (its dds.domain replaced by `domain` when given)
// and the DDS Security identity it names. What is wrong is said on stderr (file, key, value,
// what to do) and nothing is returned.
std::optional<Startup> load_startup(const std::string& path, std::optional<int> domain);

// robstrided --check: each bus's motors, its budget arithmetic, and DDS Security's state.
void print_check(const Startup& startup, const std::string& path);

}  // namespace robstrided
