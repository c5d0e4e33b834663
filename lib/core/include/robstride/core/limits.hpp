// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "robstride/core/setpoint.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::core {

// A motor's configured envelope. Every setpoint is checked against it before
// it reaches the bus thread.
struct MotorLimits {
  float position_min = -12.57F;
  float position_max = 12.57F;
  float velocity = 0;  // |v| ≤ velocity
  float torque = 0;
  float current = 0;
  float kp = 0;
  float kd = 0;
  friend bool operator==(const MotorLimits&, const MotorLimits&) = default;
};

// The manual's ranges of `spec`, as limits: the widest a user may configure.
MotorLimits limits_from_ranges(const protocol::Ranges& ranges) noexcept;

// Why a configured limit is not acceptable; nothing when every one is.
std::optional<std::string> limits_problem(const MotorLimits& limits, const protocol::Ranges& ranges);

enum class LimitOutcome : std::uint8_t { accepted, clamped, rejected };

struct LimitResult {
  LimitOutcome outcome = LimitOutcome::accepted;
  Setpoint setpoint;                     // clamped when outcome is clamped
  FieldMask clamped = 0;                 // the fields clamped (SetpointField bits)
  const char* rejected_field = nullptr;  // the non-finite field, when rejected
};

// Clamps each field the mode uses into `limits`; refuses a setpoint with a
// NaN or infinite field (no safe value can be guessed for it).
LimitResult apply_limits(const Setpoint& setpoint, const MotorLimits& limits) noexcept;
// The name of the first field of `setpoint` that is not a finite number, or null: what makes
// apply_limits reject a setpoint whatever the limits.
const char* non_finite_field(const Setpoint& setpoint) noexcept;

// "position 3.2 clamped to 2.0, torque …" for a report.
std::string describe_limit_result(const Setpoint& requested, const LimitResult& result);

}  // namespace robstride::core
