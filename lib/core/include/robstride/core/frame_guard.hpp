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
  double can_timeout_ticks = 0;        // the only canTimeout value that may be written
  bool any_can_timeout = false;        // robstridectl --direct --disable-owned-param-guard: skip that check
  LimitSide side = LimitSide::inside;  // past a limit: pulled back, nothing pushes further out
  // Near a limit, or heading for it: nothing pushes out, and an MIT frame brakes with at least hold_kd.
  LimitSide approach = LimitSide::inside;
  float hold_kp = 0;  // a motor with hold gains is pulled back past a limit; near one, braked with hold_kd
  float hold_kd = 0;
  // Past a limit, the stiffness of the pull to it: ramping up to hold_kp since the joint went past (or
  // was enabled there), so a joint enabled far outside its limits is not thrown back.
  float pull_kp = 0;
};

// Which limit `position` is past (side), and which it is near (approach): within `band` of it now,
// or within `band` of it after `lookahead_s` more at `velocity` (a frame stands until the next one,
// and the feedback it was decided on is already old).
struct LimitSides {
  LimitSide side = LimitSide::inside;
  LimitSide approach = LimitSide::inside;
};
LimitSides limit_sides(float position, float velocity, float lookahead_s, const MotorLimits& limits,
                       float band) noexcept;

enum class GuardOutcome : std::uint8_t { passed, clamped, blocked };

struct GuardedFrame {
  protocol::Message frame;
  GuardOutcome outcome = GuardOutcome::passed;
};

// The last check before a frame reaches a motor, whoever built it (the
// motor's own loop, an admin operation, start-up configuration, a reload):
// every value that can move the motor is clamped into the envelope; near a
// position limit (or heading for it) nothing may push outward (MIT torque and
// velocity, spd_ref, iq_ref) and MIT frames brake, and past it an MIT frame
// pulls back to the limit with at least the hold gains. A parameter write
// that cannot be made safe (canTimeout other than configured, an unused
// run_mode) is replaced by a read of the same parameter, so the slot still
// carries a harmless frame and its sender sees no acknowledgement of a write.
GuardedFrame guard_frame(const protocol::Message& frame, const FrameEnvelope& envelope) noexcept;

}  // namespace robstride::core
