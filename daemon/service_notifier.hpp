// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace robstrided {

// Where the daemon's readiness, status line and watchdog pings go.
class ServiceNotifier {
 public:
  ServiceNotifier() = default;
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  ServiceNotifier(ServiceNotifier&&) = delete;
  ServiceNotifier& operator=(ServiceNotifier&&) = delete;
  virtual ~ServiceNotifier() = default;
  // sd_notify(3) assignments, newline-separated: "READY=1\nSTATUS=…".
  virtual void notify(const std::string& assignments) = 0;
};

// systemd's notification socket ($NOTIFY_SOCKET); silent when not started by systemd.
class SystemdNotifier final : public ServiceNotifier {
 public:
  void notify(const std::string& assignments) override;
};

// The watchdog period systemd expects pings within (WatchdogSec=), when it set one for us.
std::optional<std::int64_t> systemd_watchdog_ns();

}  // namespace robstrided
