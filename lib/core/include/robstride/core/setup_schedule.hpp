// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robstride/core/admin.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/schedule.hpp"

namespace robstride::core {

// When each motor's start-up configuration (canTimeout, params, run_mode) runs:
// when it is first seen, and again when it returns from offline. One that got no
// answer is tried again after a pause that doubles (a motor that answers its polls
// but missed a few frames must not stay unusable); one the motor refused waits
// for the motor to go offline or for a clear-fault. Fixed storage.
class SetupSchedule {
 public:
  static constexpr std::int64_t kRetryFirstNs = 100'000'000;
  static constexpr std::int64_t kRetryMaxNs = 5'000'000'000;

  // The motor is online, unconfigured and waits for a configuration that may run.
  [[nodiscard]] bool startable(std::size_t motor, const MotorStatus& status) const noexcept;
  [[nodiscard]] bool due(std::size_t motor, const MotorStatus& status, std::int64_t now_ns) const noexcept;
  // Offline: the next sighting starts afresh.
  void forget(std::size_t motor) noexcept;
  // Asked for now (an enable waits for it, or a clear-fault): no pause, not blocked.
  void run_now(std::size_t motor) noexcept;
  struct Outcome {
    bool enable = false;            // configured, and the config enables it on start: the first time only
    std::uint32_t retry_in_ms = 0;  // timed out: when it is tried again
  };
  Outcome finished(std::size_t motor, AdminStatus status, bool enable_on_start, std::int64_t now_ns) noexcept;

 private:
  std::array<std::int64_t, kMaxMotorsPerBus> retry_at_ns_{};
  std::array<std::int64_t, kMaxMotorsPerBus> backoff_ns_{};
  std::array<bool, kMaxMotorsPerBus> blocked_{};
  std::array<bool, kMaxMotorsPerBus> started_once_{};
};

}  // namespace robstride::core
