// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <csignal>

namespace robstridectl {

// While one lives, SIGINT and SIGTERM end a move (through its disable) or a recording (with its
// file closed properly), not the process; the old handlers come back afterwards.
class StopSignals {
 public:
  StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  StopSignals(StopSignals&&) = delete;
  StopSignals& operator=(StopSignals&&) = delete;
  ~StopSignals();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// The signal that arrived since the newest StopSignals began, or 0.
int stop_signal_received() noexcept;
// "SIGINT" or "SIGTERM".
const char* stop_signal_name(int signal_number) noexcept;

}  // namespace robstridectl
