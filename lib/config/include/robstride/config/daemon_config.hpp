// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>
#include <vector>

#include "robstride/config/sim_setup.hpp"
#include "robstride/core/bus_budget.hpp"
#include "robstride/core/settings.hpp"

namespace robstride::config {

// dds.security (docs/security.md): off unless the section is there.
struct DdsSecuritySettings {
  bool enabled = false;
  std::string keystore = "/etc/robstrided/keystore";
  std::string identity = "robstrided";
};

struct DdsSettings {
  DdsSecuritySettings security;
  int domain = 0;
  std::string topic_prefix = "rt/robstride/";
  double state_rate_hz = 0;  // state samples per bus per second; 0: the fastest motor's rate
  double diagnostics_rate_hz = 1;
};

// robstrided's whole configuration, checked: every value is in range, names
// and ids are unique, every bus fits its budget.
// With dds.security on, the highest domain id: the governance the keystore signs names 0 to 230,
// all that Cyclone's access-control plugin reads.
inline constexpr int kMaxSecuredDomain = 230;

struct DaemonConfig {
  DdsSettings dds;
  core::RealtimeSettings realtime;
  std::vector<core::BusSettings> buses;
  std::map<std::string, SimSetup> sim_buses;  // by bus name, for interface: sim
  std::vector<core::BusBudget> budgets;       // one per bus, in order
};

DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source_name);
DaemonConfig load_daemon_config(const std::string& path);

}  // namespace robstride::config
