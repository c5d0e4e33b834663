// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/setup_schedule.hpp"

#include <algorithm>

namespace robstride::core {

bool SetupSchedule::startable(std::size_t motor, const MotorStatus& status) const noexcept {
  return !status.configured && !blocked_[motor] && status.lifecycle == Lifecycle::disabled && status.replies > 0;
}

bool SetupSchedule::due(std::size_t motor, const MotorStatus& status, std::int64_t now_ns) const noexcept {
  return startable(motor, status) && now_ns >= retry_at_ns_[motor];
}

void SetupSchedule::forget(std::size_t motor) noexcept {
  blocked_[motor] = false;
  retry_at_ns_[motor] = 0;
  backoff_ns_[motor] = 0;
}

void SetupSchedule::run_now(std::size_t motor) noexcept {
  blocked_[motor] = false;
  retry_at_ns_[motor] = 0;
}

SetupSchedule::Outcome SetupSchedule::finished(std::size_t motor, AdminStatus status, bool enable_on_start,
                                               std::int64_t now_ns) noexcept {
  Outcome outcome;
  if (status == AdminStatus::ok) {
    outcome.enable = enable_on_start && !started_once_[motor];
    started_once_[motor] = true;
    backoff_ns_[motor] = 0;
  } else if (status == AdminStatus::timeout) {
    backoff_ns_[motor] = std::clamp(2 * backoff_ns_[motor], kRetryFirstNs, kRetryMaxNs);
    retry_at_ns_[motor] = now_ns + backoff_ns_[motor];
    outcome.retry_in_ms = static_cast<std::uint32_t>(backoff_ns_[motor] / 1'000'000);
  } else {
    blocked_[motor] = true;
  }
  return outcome;
}

}  // namespace robstride::core
