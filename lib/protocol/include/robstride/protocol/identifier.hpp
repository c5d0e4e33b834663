// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace robstride::protocol {

// Communication types of the private protocol (manual §4.1, reference §A4).
enum class CommType : std::uint8_t {
  get_device_id = 0,
  mit_command = 1,
  feedback = 2,
  enable = 3,
  stop = 4,
  set_zero = 6,
  set_can_id = 7,
  param_read = 17,
  param_write = 18,
  fault_report = 21,
  save = 22,
  set_baud = 23,
  active_report = 24,
  set_protocol = 25,
};

// Returns the type if `value` is one the manuals document; undocumented
// firmware-internal types (5, 8..16, 19, 20) are not.
std::optional<CommType> comm_type_from_int(std::uint8_t value) noexcept;

// The 29-bit identifier: bits 28..24 type, 23..8 "data area 2", 7..0 low byte.
// Requests carry host id in 15..8 and target motor in 7..0; replies swap them.
struct FrameId {
  std::uint8_t type = 0;
  std::uint16_t data16 = 0;
  std::uint8_t low8 = 0;

  [[nodiscard]] std::uint8_t bits23_16() const noexcept { return static_cast<std::uint8_t>(data16 >> 8); }
  [[nodiscard]] std::uint8_t bits15_8() const noexcept { return static_cast<std::uint8_t>(data16 & 0xFF); }

  friend bool operator==(const FrameId&, const FrameId&) = default;
};

constexpr std::uint32_t pack_id(FrameId id) noexcept {
  return (static_cast<std::uint32_t>(id.type & 0x1F) << 24) | (static_cast<std::uint32_t>(id.data16) << 8) | id.low8;
}

constexpr FrameId unpack_id(std::uint32_t raw) noexcept {
  return FrameId{static_cast<std::uint8_t>((raw >> 24) & 0x1F), static_cast<std::uint16_t>((raw >> 8) & 0xFFFF),
                 static_cast<std::uint8_t>(raw & 0xFF)};
}

// Request id: type, the byte for bits 23..16, host id in 15..8, target motor in 7..0.
constexpr std::uint32_t request_id(CommType type, std::uint8_t bits23_16, std::uint8_t host_id,
                                   std::uint8_t motor_id) noexcept {
  return pack_id(
      FrameId{static_cast<std::uint8_t>(type), static_cast<std::uint16_t>((bits23_16 << 8) | host_id), motor_id});
}

// Reply id: type, the byte for bits 23..16, motor id in 15..8, host id in 7..0.
constexpr std::uint32_t reply_id(CommType type, std::uint8_t bits23_16, std::uint8_t motor_id,
                                 std::uint8_t host_id) noexcept {
  return request_id(type, bits23_16, motor_id, host_id);
}

// The destination byte of a type-0 device-id reply (instead of the host id).
inline constexpr std::uint8_t kDeviceIdReplyMarker = 0xFE;
// Host id used by the vendor's tools and manual examples.
inline constexpr std::uint8_t kDefaultHostId = 0xFD;
// Motor id a motor has when it leaves the factory.
inline constexpr std::uint8_t kFactoryMotorId = 0x7F;

}  // namespace robstride::protocol
