// SPDX-License-Identifier: Apache-2.0
#include "service_notifier.hpp"

#include <systemd/sd-daemon.h>

namespace robstrided {

void SystemdNotifier::notify(const std::string& assignments) { sd_notify(0, assignments.c_str()); }

std::optional<std::int64_t> systemd_watchdog_ns() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) {
    return std::nullopt;
  }
  return static_cast<std::int64_t>(usec) * 1000;
}

}  // namespace robstrided
