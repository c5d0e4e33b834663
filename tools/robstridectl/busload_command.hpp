// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

namespace robstridectl {

struct BusloadOptions {
  std::string interface;
  double duration_s = 1.0;
  std::uint32_t bitrate = 1000000;  // SocketCAN does not say it for every adapter (vcan has none)
  bool json = false;
};

// Listens on a CAN interface (passively: nothing is sent, a daemon may own it) and says how busy
// it is: frames, bits on the wire with the stuff bits really sent, and the load of the whole run
// and of its busiest 100 ms, at `bitrate`.
int run_busload(const BusloadOptions& options, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
