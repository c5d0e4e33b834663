// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/flash_guard.hpp"

#include <algorithm>
#include <cmath>

namespace robstride::core {

namespace {
constexpr double kHourNs = 3600e9;
}  // namespace

FlashGuard::FlashGuard(std::int64_t min_interval_ns, int per_hour) noexcept
    : min_interval_ns_(std::max<std::int64_t>(min_interval_ns, 0)),
      per_hour_(std::max(per_hour, 1)),
      budget_(per_hour_) {}

std::int64_t FlashGuard::take(std::int64_t now_ns) noexcept {
  if (last_refill_ns_ != 0) {
    budget_ = std::min(per_hour_, budget_ + static_cast<double>(now_ns - last_refill_ns_) * per_hour_ / kHourNs);
  }
  last_refill_ns_ = now_ns;
  std::int64_t wait = 0;
  if (stored_once_) {
    wait = std::max<std::int64_t>(wait, last_store_ns_ + min_interval_ns_ - now_ns);
  }
  if (budget_ < 1.0) {
    wait = std::max(wait, static_cast<std::int64_t>(std::ceil((1.0 - budget_) * kHourNs / per_hour_)));
  }
  if (wait > 0) {
    return wait;
  }
  budget_ -= 1.0;
  last_store_ns_ = now_ns;
  stored_once_ = true;
  ++stores_;
  return 0;
}

}  // namespace robstride::core
