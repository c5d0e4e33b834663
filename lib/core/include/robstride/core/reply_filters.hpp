// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/core/settings.hpp"

namespace robstride::core {

// The kernel filters that keep other traffic off the bus thread. Per motor: its private-protocol
// replies (29-bit, the motor id in bits 15..8, the host id in 7..0, whichever host id it answers)
// and its MIT-protocol ones (11-bit, the motor id in bits 7..0: uid and parameter replies, and the
// answers to the probe that finds a motor configured in the wrong protocol). Once per bus: MIT
// status and fault replies, which come from the host id.
inline constexpr std::size_t kReplyFiltersPerMotor = 2;

inline std::array<can::CanFilter, kReplyFiltersPerMotor> motor_reply_filters(std::uint8_t motor_id) noexcept {
  return {can::CanFilter{static_cast<std::uint32_t>(motor_id) << 8, 0xFF00, true},
          can::CanFilter{motor_id, 0x0FF, false}};
}

inline can::CanFilter mit_status_filter(std::uint8_t host_id) noexcept { return can::CanFilter{host_id, 0x7FF, false}; }

// A bus's filters, built without allocating (a set-id moves a motor's on the bus thread).
class ReplyFilters {
 public:
  static constexpr std::size_t kCapacity = kReplyFiltersPerMotor * kMaxMotorsPerBus + 1;

  void build(std::span<const std::uint8_t> motor_ids, std::uint8_t host_id) noexcept {
    count_ = 0;
    filters_[count_++] = mit_status_filter(host_id);
    for (const std::uint8_t id : motor_ids.first(std::min(motor_ids.size(), kMaxMotorsPerBus))) {
      for (const can::CanFilter& f : motor_reply_filters(id)) {
        filters_[count_++] = f;
      }
    }
  }
  [[nodiscard]] std::span<const can::CanFilter> view() const noexcept { return {filters_.data(), count_}; }

 private:
  std::array<can::CanFilter, kCapacity> filters_{};
  std::size_t count_ = 0;
};

inline std::vector<can::CanFilter> reply_filters(const BusSettings& bus) {
  std::vector<std::uint8_t> ids;
  for (const auto& m : bus.motors) {
    ids.push_back(m.id);
  }
  ReplyFilters filters;
  filters.build(ids, bus.host_id);
  return {filters.view().begin(), filters.view().end()};
}

}  // namespace robstride::core
