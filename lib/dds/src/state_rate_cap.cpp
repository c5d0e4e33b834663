// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/state_rate_cap.hpp"

#include <algorithm>

namespace robstride::dds {

void StateRateCap::accrue(std::int64_t now_ns) noexcept {
  const std::int64_t elapsed_ns = now_ns - credit_time_ns_;
  credit_ns_ = std::min(2 * period_ns_, credit_ns_ + elapsed_ns + elapsed_ns / kCatchUp);
  credit_time_ns_ = now_ns;
}

void StateRateCap::spend() noexcept { credit_ns_ = std::max<std::int64_t>(0, credit_ns_ - period_ns_); }

std::int64_t StateRateCap::due_ns() const noexcept {
  const std::int64_t short_ns = std::max<std::int64_t>(0, period_ns_ - credit_ns_);
  // The fewest ns whose credit (with the catch-up, rounded down in accrue) covers short_ns.
  return credit_time_ns_ + (short_ns * kCatchUp + kCatchUp) / (kCatchUp + 1);
}

}  // namespace robstride::dds
