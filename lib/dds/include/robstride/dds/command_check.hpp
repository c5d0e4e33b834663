// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "robstride/core/limits.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::dds {

// A client's setpoint, checked before it reaches a motor's mailbox: a known
// mode, finite fields, and no field the mode does not use (a non-zero kp in a
// velocity setpoint is a client bug, not something to ignore). The limits are
// the bus thread's alone: it clamps with the ones it runs now (a reload's), so
// no other thread holds a copy that could go stale.
Result<core::Setpoint, std::string> check_setpoint(const msg::MotorSetpoint& sample, std::uint64_t sequence);

}  // namespace robstride::dds
