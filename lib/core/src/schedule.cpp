// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/schedule.hpp"

#include <algorithm>
#include <limits>

namespace robstride::core {

namespace {

std::array<SlotTiming, kMaxMotorsPerBus> clock_only(std::span<const double> rates_hz) noexcept {
  std::array<SlotTiming, kMaxMotorsPerBus> timings{};
  for (std::size_t i = 0; i < std::min(rates_hz.size(), kMaxMotorsPerBus); ++i) {
    timings[i] = SlotTiming{rates_hz[i], rates_hz[i]};
  }
  return timings;
}

}  // namespace

Schedule::Schedule(std::span<const SlotTiming> timings, std::int64_t start_ns, SchedulePlan plan) noexcept
    : count_(std::min(timings.size(), kMaxMotorsPerBus)) {
  std::int64_t shortest = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < count_; ++i) {
    slots_[i].period_ns = static_cast<std::int64_t>(1e9 / timings[i].clock_hz);
    slots_[i].min_gap_ns = static_cast<std::int64_t>(1e9 / timings[i].max_hz);
    shortest = std::min(shortest, slots_[i].period_ns);
  }
  // Spread: motor i starts i/n of the shortest period in, so with equal rates the
  // frames are evenly spaced and with mixed rates no two start together.
  for (std::size_t i = 0; i < count_; ++i) {
    slots_[i].offset_ns =
        plan == SchedulePlan::grouped ? 0 : shortest * static_cast<std::int64_t>(i) / static_cast<std::int64_t>(count_);
    slots_[i].due_ns = start_ns + slots_[i].offset_ns;
  }
  if (count_ > 0) {
    const auto divisor = plan == SchedulePlan::grouped ? 1 : static_cast<std::int64_t>(count_);
    spacing_ns_ = std::max<std::int64_t>(shortest / divisor, 1);
  }
}

void Schedule::start_on_grid(std::int64_t now_ns, double phase) noexcept {
  const auto offset = static_cast<std::int64_t>(std::clamp(phase, 0.0, 1.0) * static_cast<double>(spacing_ns_));
  const std::int64_t ahead = ((offset - now_ns) % spacing_ns_ + spacing_ns_) % spacing_ns_;
  rebase(now_ns + ahead);
}

Schedule::Schedule(std::span<const double> rates_hz, std::int64_t start_ns) noexcept
    : Schedule(std::span<const SlotTiming>(clock_only(rates_hz).data(), std::min(rates_hz.size(), kMaxMotorsPerBus)),
               start_ns, SchedulePlan::spread) {}

std::int64_t Schedule::next_due_ns() const noexcept {
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < count_; ++i) {
    next = std::min(next, slots_[i].due_ns);
  }
  return next;
}

}  // namespace robstride::core
