// SPDX-License-Identifier: Apache-2.0
// Bus snapshots and motor events as the IDL's samples.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robstride/core/bus_loop.hpp"
#include "robstride/dds/event_kinds.hpp"
#include "robstride/dds/messages.hpp"

namespace robstride::dds {

// The state sample of one bus; `motors` holds its sequence's elements (out points into it).
void to_state(const core::BusSettings& bus, const core::BusSnapshot& snapshot, std::uint64_t sequence_number,
              std::vector<msg::MotorState>& motors, msg::BusState& out);
void to_diagnostics(const core::BusSettings& bus, const core::BusSnapshot& snapshot,
                    std::vector<msg::MotorDiagnostics>& motors, msg::BusDiagnostics& out);
// The events topic's kind of a motor event: fault, timeout, online, position_limit, …
EventKind event_kind(const core::MotorEvent& event);

}  // namespace robstride::dds
