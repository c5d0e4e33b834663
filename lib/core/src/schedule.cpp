#include "robstride/core/schedule.hpp"

#include <algorithm>
#include <limits>

namespace robstride::core {

Schedule::Schedule(std::span<const double> rates_hz, std::int64_t start_ns) noexcept
    : count_(std::min(rates_hz.size(), kMaxMotorsPerBus)) {
  std::int64_t shortest = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < count_; ++i) {
    slots_[i].period_ns = static_cast<std::int64_t>(1e9 / rates_hz[i]);
    shortest = std::min(shortest, slots_[i].period_ns);
  }
  // Motor i starts i/n of the shortest period in: with equal rates the
  // frames are evenly spaced; with mixed rates no two start together.
  for (std::size_t i = 0; i < count_; ++i) {
    slots_[i].offset_ns = shortest * static_cast<std::int64_t>(i) / static_cast<std::int64_t>(count_);
    slots_[i].due_ns = start_ns + slots_[i].offset_ns;
  }
}

std::int64_t Schedule::next_due_ns() const noexcept {
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < count_; ++i) {
    next = std::min(next, slots_[i].due_ns);
  }
  return next;
}

}  // namespace robstride::core
