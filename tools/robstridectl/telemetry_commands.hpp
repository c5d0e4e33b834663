// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

#include "daemon_client.hpp"
#include "daemon_commands.hpp"

namespace robstridectl {

struct FollowOptions {
  bool follow = false;    // -f: keep printing what comes, until Ctrl-C or the duration
  double duration_s = 0;  // with follow: stop after this long (0: until Ctrl-C)
};

// The daemon's events (the newest it kept, then, with follow, each as it comes), of `motors`
// (all when empty): one line each, or one JSON object per line.
int run_events(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
               const FollowOptions& follow, std::ostream& out, std::ostream& err);
// One diagnostics sample as `robstridectl diagnostics --json` prints it (robstride-web sends the same).
nlohmann::json diagnostics_json(const robstride::dds::msg::BusDiagnostics& diagnostics);
// Each bus's newest diagnostics (of `buses`, all when empty), or with follow every sample.
int run_diagnostics(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& buses,
                    const FollowOptions& follow, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
