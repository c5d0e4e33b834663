// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace robstride::core {

// What a client can ask a motor to do. `damp` is MIT with kp = 0 and the
// configured kd; `hold` keeps the position measured when it was asked.
enum class ControlMode : std::uint8_t { mit, position, velocity, current, damp, hold };

std::string_view control_mode_name(ControlMode mode) noexcept;
// The mode of that name ("position"), if there is one.
std::optional<ControlMode> control_mode_named(std::string_view name) noexcept;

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

}  // namespace robstride::core
