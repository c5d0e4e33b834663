// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "robstride/core/limits.hpp"
#include "robstride/protocol/messages.hpp"

namespace robstride::core {

// Where the measured position stands against the configured position limits.
enum class LimitSide : std::int8_t { below = -1, inside = 0, above = 1 };

// What a motor's frames may ask for. The bus loop fills it from the motor's
// settings and its trusted feedback; robstridectl --direct from the model.
struct FrameEnvelope {
  MotorLimits limits;
  double can_timeout_ticks = 0;  // the only canTimeout value that may be written
  bool any_can_timeout = false;  // robstridectl --direct --allow-watchdog-off: skip that check
  LimitSide side = LimitSide::inside;
};

enum class GuardOutcome : std::uint8_t { passed, clamped, blocked };

struct GuardedFrame {
  protocol::Message frame;
  GuardOutcome outcome = GuardOutcome::passed;
};

// The last check before a frame reaches a motor, whoever built it (the
// motor's own loop, an admin operation, start-up configuration, a reload):
// every value that can move the motor is clamped into the envelope, and
// beyond a position limit nothing may push further out. A parameter write
// that cannot be made safe (canTimeout other than configured, an unused
// run_mode) is replaced by a read of the same parameter, so the slot still
// carries a harmless frame and its sender sees no acknowledgement of a write.
GuardedFrame guard_frame(const protocol::Message& frame, const FrameEnvelope& envelope) noexcept;

}  // namespace robstride::core
