// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "robstride/client/daemon_client.hpp"

namespace robstride_web {

// One sample of a daemon topic as it came over DDS (CDR, encapsulation header first), for the
// Foxglove relay.
struct DaemonSample {
  robstride::client::DaemonClient::Recorded topic = robstride::client::DaemonClient::Recorded::state;
  std::vector<std::byte> cdr;
  std::int64_t written_ns = 0;  // when the daemon wrote it, ns since the Unix epoch
  std::string bus;              // a state's, event's or diagnostics' bus; empty for parameters
};

}  // namespace robstride_web
