// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

#include "robstride/core/bus_loop.hpp"

namespace robstrided {

struct BusCounts {
  std::size_t motors = 0;
  std::size_t online = 0;
  std::size_t configured = 0;
  std::size_t enabled = 0;
  std::size_t faulted = 0;
};

BusCounts count_motors(const robstride::core::BusSnapshot& snapshot) noexcept;

// Each bus's motor counts as the DDS publisher thread last saw them, for the service
// supervisor on the main thread. Neither is a real-time thread, so a mutex will do.
class FleetStatus {
 public:
  explicit FleetStatus(std::size_t buses) : counts_(buses) {}
  void update(std::size_t bus, const BusCounts& counts) {
    const std::lock_guard lock(mutex_);
    counts_.at(bus) = counts;
  }
  [[nodiscard]] std::vector<BusCounts> read() const {
    const std::lock_guard lock(mutex_);
    return counts_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<BusCounts> counts_;
};

}  // namespace robstrided
