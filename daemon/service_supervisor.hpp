// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fleet_status.hpp"
#include "service_notifier.hpp"

namespace robstrided {

struct SupervisedBus {
  std::string name;
  std::function<std::int64_t()> last_step_ns;  // monotonic; 0 before the loop's first step
  std::int64_t stall_after_ns = 1'000'000'000;
};

// Tells systemd the truth about the daemon: READY=1 once every motor is configured (or,
// for motors that never answer, once `ready_within_ns` has passed), a STATUS= line when
// the summary changes, and WATCHDOG=1 only while every bus thread keeps stepping, so a
// stuck loop stops the pings and systemd restarts the service.
class ServiceSupervisor {
 public:
  ServiceSupervisor(std::vector<SupervisedBus> buses, std::size_t motors, const FleetStatus& fleet,
                    ServiceNotifier& notifier, std::int64_t start_ns, std::int64_t ready_within_ns);

  // The main thread calls this a few times per watchdog period.
  void tick(std::int64_t now_ns);
  void stopping();

  [[nodiscard]] bool ready() const noexcept { return ready_; }
  [[nodiscard]] const std::string& status() const noexcept { return status_; }

 private:
  [[nodiscard]] std::vector<std::string> stalled(std::int64_t now_ns) const;
  [[nodiscard]] std::string summary(const std::vector<BusCounts>& counts) const;

  std::vector<SupervisedBus> buses_;
  std::size_t motors_;
  const FleetStatus& fleet_;
  ServiceNotifier& notifier_;
  std::int64_t start_ns_;
  std::int64_t ready_within_ns_;
  bool ready_ = false;
  std::string status_;
};

}  // namespace robstrided
