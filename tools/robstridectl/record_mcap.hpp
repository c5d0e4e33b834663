// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "client_types.hpp"

namespace robstridectl {

struct McapRecordOptions {
  std::string file;
  double duration_s = 0;
  std::vector<std::string> topics;  // state, events, diagnostics; empty: all three
  double max_mib = 0;               // 0: no limit
};

// The daemon's topics as they arrive into an MCAP file (lib/recording) for the duration, until
// the size limit, or until SIGINT or SIGTERM; the file is closed properly in every case.
int run_record_mcap(DaemonClient& client, const McapRecordOptions& options, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
