// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "direct_requester.hpp"
#include "telemetry_commands.hpp"

namespace robstridectl {

// Telemetry without a daemon: each motor is polled with parameter reads (type 17 of run_mode,
// mechPos, mechVel, iqf, VBUS), which change nothing on it, whatever its state. Motors are CAN
// ids; a motor that does not answer is said and makes the exit code 1.
int run_direct_status(DirectRequester& bus, const std::vector<std::string>& motors, bool json, std::ostream& out,
                      std::ostream& err);
// The same, refreshed until Ctrl-C or `duration_s`.
int run_direct_watch(DirectRequester& bus, const std::vector<std::string>& motors, double duration_s, bool json,
                     std::ostream& out, std::ostream& err);
// Samples as CSV (- for standard output) for `duration_s`, as fast as the reads allow.
int run_direct_record(DirectRequester& bus, const std::vector<std::string>& motors, const std::string& file,
                      double duration_s, std::ostream& out, std::ostream& err);

}  // namespace robstridectl
