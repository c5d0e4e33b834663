// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "robstride/core/named.hpp"
#include "robstride/protocol/firmware.hpp"

namespace robstride::core {

// What a client can ask a motor to do. `damp` is MIT with kp = 0 and the
// configured kd; `hold` keeps the position measured when it was asked.
enum class ControlMode : std::uint8_t { mit, position, velocity, current, damp, hold };

struct Setpoint {
  ControlMode mode = ControlMode::damp;
  float position = 0;        // rad: mit, position (CSP)
  float velocity = 0;        // rad/s: mit, velocity
  float kp = 0;              // mit
  float kd = 0;              // mit
  float torque = 0;          // N·m feed-forward: mit
  float current = 0;         // A: current (iq_ref)
  float velocity_limit = 0;  // rad/s: position (limit_spd); 0 takes the configured velocity limit
  float current_limit = 0;   // A: velocity (limit_cur); 0 takes the configured current limit
  float acceleration = 0;    // rad/s²: velocity (acc_rad); 0 leaves the motor's value
  std::uint64_t sequence = 0;
};

// A setpoint's numeric fields, each a bit of a FieldMask (the bits LimitResult::clamped reports).
enum class SetpointField : std::uint16_t {
  position = 1U << 0,
  velocity = 1U << 1,
  torque = 1U << 2,
  current = 1U << 3,
  kp = 1U << 4,
  kd = 1U << 5,
  velocity_limit = 1U << 6,
  current_limit = 1U << 7,
  acceleration = 1U << 8,
};
using FieldMask = std::uint16_t;

constexpr FieldMask mask(SetpointField field) noexcept { return static_cast<FieldMask>(field); }
template <typename... Fields>
constexpr FieldMask mask(SetpointField first, Fields... rest) noexcept {
  return static_cast<FieldMask>(mask(first) | mask(rest...));
}

struct SetpointFieldInfo {
  SetpointField value;
  std::string_view name;
  float Setpoint::*member;
};

inline constexpr std::array<SetpointFieldInfo, 9> kSetpointFields{{
    {SetpointField::position, "position", &Setpoint::position},
    {SetpointField::velocity, "velocity", &Setpoint::velocity},
    {SetpointField::kp, "kp", &Setpoint::kp},
    {SetpointField::kd, "kd", &Setpoint::kd},
    {SetpointField::torque, "torque", &Setpoint::torque},
    {SetpointField::current, "current", &Setpoint::current},
    {SetpointField::velocity_limit, "velocity_limit", &Setpoint::velocity_limit},
    {SetpointField::current_limit, "current_limit", &Setpoint::current_limit},
    {SetpointField::acceleration, "acceleration", &Setpoint::acceleration},
}};

// Everything a control mode means, in one place: its name (configuration, CLI, logs), the
// fields a setpoint of it carries (the DDS check refuses any other that is not 0; the limits
// clamp every one of these, each to its own limit) and the firmware run_mode (0x7005) it
// streams in (mit, damp and hold are all type-1 frames).
struct ControlModeInfo {
  ControlMode value;
  std::string_view name;
  FieldMask carries;
  std::int32_t run_mode;
};

inline constexpr std::array<ControlModeInfo, 6> kControlModes{{
    {ControlMode::mit, "mit",
     mask(SetpointField::position, SetpointField::velocity, SetpointField::kp, SetpointField::kd,
          SetpointField::torque),
     protocol::run_mode::operation_control},
    {ControlMode::position, "position", mask(SetpointField::position, SetpointField::velocity_limit),
     protocol::run_mode::csp},
    {ControlMode::velocity, "velocity",
     mask(SetpointField::velocity, SetpointField::current_limit, SetpointField::acceleration),
     protocol::run_mode::velocity},
    {ControlMode::current, "current", mask(SetpointField::current), protocol::run_mode::current},
    {ControlMode::damp, "damp", mask(SetpointField::kd), protocol::run_mode::operation_control},
    {ControlMode::hold, "hold", 0, protocol::run_mode::operation_control},
}};

// A value outside the enum (only a bad cast makes one) reads as damp, the mode that moves nothing.
constexpr const ControlModeInfo& control_mode_info(ControlMode mode) noexcept {
  const auto index = static_cast<std::size_t>(mode);
  return index < kControlModes.size() ? kControlModes[index]
                                      : kControlModes[static_cast<std::size_t>(ControlMode::damp)];
}
static_assert(
    [] {
      for (std::size_t i = 0; i < kControlModes.size(); ++i) {
        if (static_cast<std::size_t>(kControlModes[i].value) != i) {
          return false;
        }
      }
      return true;
    }(),
    "kControlModes is indexed by ControlMode");

constexpr bool carries(ControlMode mode, SetpointField field) noexcept {
  return (control_mode_info(mode).carries & mask(field)) != 0;
}
constexpr std::string_view control_mode_name(ControlMode mode) noexcept { return name_in(kControlModes, mode); }
constexpr std::optional<ControlMode> control_mode_named(std::string_view name) noexcept {
  return value_in(kControlModes, name);
}
// The firmware mode that streams `mode`.
constexpr std::int32_t run_mode_of(ControlMode mode) noexcept { return control_mode_info(mode).run_mode; }

}  // namespace robstride::core
