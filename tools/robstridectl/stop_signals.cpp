// SPDX-License-Identifier: Apache-2.0
#include "stop_signals.hpp"

#include <atomic>

namespace robstridectl {

namespace {

std::atomic<int> stop_signal{0};

extern "C" void on_stop_signal(int signal_number) { stop_signal.store(signal_number); }

}  // namespace

StopSignals::StopSignals() {
  stop_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int stop_signal_received() noexcept { return stop_signal.load(); }

const char* stop_signal_name(int signal_number) noexcept { return signal_number == SIGINT ? "SIGINT" : "SIGTERM"; }

}  // namespace robstridectl
