// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "client_types.hpp"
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
// One diagnostics sample, `age_ns` old: a line per bus and per motor, or one JSON object with its
// age_ms and stale; a stale one (older than client::kStaleDiagnosticsNs) is said first.
void print_diagnostics(const robstride::dds::msg::BusDiagnostics& diagnostics, std::int64_t age_ns, bool as_json,
                       std::ostream& out);
// Each bus's newest diagnostics (of `buses`, all when empty), or with follow every sample.
int run_diagnostics(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& buses,
                    const FollowOptions& follow, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
