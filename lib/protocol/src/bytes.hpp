// SPDX-License-Identifier: Apache-2.0
// Byte order and float checks both protocols' codecs use (private 29-bit, MIT 11-bit).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "robstride/protocol/can_frame.hpp"

namespace robstride::protocol {

inline bool all_finite(std::initializer_list<float> values) noexcept {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

inline void put_be16(CanFrame& frame, std::size_t offset, std::uint16_t value) noexcept {
  frame.data[offset] = static_cast<std::uint8_t>(value >> 8);
  frame.data[offset + 1] = static_cast<std::uint8_t>(value & 0xFF);
}

inline std::uint16_t get_be16(const CanFrame& frame, std::size_t offset) noexcept {
  return static_cast<std::uint16_t>((frame.data[offset] << 8) | frame.data[offset + 1]);
}

inline void put_le16(CanFrame& frame, std::size_t offset, std::uint16_t value) noexcept {
  frame.data[offset] = static_cast<std::uint8_t>(value & 0xFF);
  frame.data[offset + 1] = static_cast<std::uint8_t>(value >> 8);
}

inline std::uint16_t get_le16(const CanFrame& frame, std::size_t offset) noexcept {
  return static_cast<std::uint16_t>(frame.data[offset] | (frame.data[offset + 1] << 8));
}

inline void put_le32(CanFrame& frame, std::size_t offset, std::uint32_t value) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    frame.data[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

inline std::uint32_t get_le32(const CanFrame& frame, std::size_t offset) noexcept {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    value |= static_cast<std::uint32_t>(frame.data[offset + i]) << (8 * i);
  }
  return value;
}

}  // namespace robstride::protocol
