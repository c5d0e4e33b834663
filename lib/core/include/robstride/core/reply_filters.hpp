// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/core/settings.hpp"

namespace robstride::core {

// Replies carry the motor id in bits 15..8 (the host id in 7..0, whichever
// host id the motor answers): one kernel filter per motor keeps other
// traffic off the bus thread.
inline can::CanFilter reply_filter(std::uint8_t motor_id) noexcept {
  return can::CanFilter{static_cast<std::uint32_t>(motor_id) << 8, 0xFF00, true};
}

inline std::vector<can::CanFilter> reply_filters(const BusSettings& bus) {
  std::vector<can::CanFilter> filters;
  for (const auto& m : bus.motors) {
    filters.push_back(reply_filter(m.id));
  }
  return filters;
}

}  // namespace robstride::core
