// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robstride/can/port.hpp"

namespace robstride::can {

// What one SocketCAN error frame says (linux/can/error.h): up to a handful of
// events, and the fault-confinement state it implies, if it implies one.
struct ErrorFrameReport {
  std::array<BusEvent, 8> events{};
  std::size_t count = 0;
  bool has_state = false;
  BusState state = BusState::error_active;
};

// `error_class` is the frame's id without the error flag; `data` its payload.
ErrorFrameReport decode_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data,
                                    std::int64_t monotonic_ns) noexcept;

}  // namespace robstride::can
