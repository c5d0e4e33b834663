// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>

namespace robstride::protocol {

// A classic CAN 2.0 frame as the codec sees it; independent of any socket API.
struct CanFrame {
  std::uint32_t id = 0;
  bool extended = true;
  bool remote = false;
  std::uint8_t dlc = 8;
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
inline constexpr std::uint32_t kMaxStandardId = 0x7FF;

}  // namespace robstride::protocol
