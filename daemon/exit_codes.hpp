// SPDX-License-Identifier: Apache-2.0
// robstrided's exit statuses, as its man page's EXIT STATUS says them.
#pragma once

namespace robstrided {

constexpr int kExitStopped = 0;      // stopped cleanly: every online motor confirmed its stop
constexpr int kExitStartup = 1;      // a configuration or start-up error, said on stderr or in the log
constexpr int kExitUsage = 2;        // a command line it cannot run, as robstridectl says it
constexpr int kExitUnconfirmed = 3;  // a motor online at the stop did not confirm it
constexpr int kExitThreadDied = 4;   // a thread ended by an exception; every motor was stopped

}  // namespace robstrided
