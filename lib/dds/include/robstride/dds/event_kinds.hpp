// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "robstride/core/named.hpp"

namespace robstride::dds {

// Every kind of Event_ the daemon publishes: the only names its `kind` field carries. The IDL's
// comment and docs/dds-interface.md ("Event kinds") list the same (tests/dds/event_kinds_test.cpp).
enum class EventKind : std::uint8_t {
  fault,
  timeout,
  offline,
  online,
  enabled,
  disabled,
  estop,
  state,
  mode_switch,
  position_limit,
  implausible_feedback,
  param_drift,
  duplicate_id,
  wrong_protocol,
  config_drift,
  setup_failed,
  bus,
  rejected_command,
  rejected_request,
  refused_request,
  sequence_restart,
  audit,
};

struct EventKindEntry {
  EventKind value;
  std::string_view name;
  std::string_view meaning;
};

inline constexpr std::array kEventKinds{
    EventKindEntry{EventKind::fault, "fault", "the motor reported a fault; it holds no torque until clear-fault"},
    EventKindEntry{EventKind::timeout, "timeout", "no fresh setpoint within command_timeout_ms: the timeout action"},
    EventKindEntry{EventKind::offline, "offline", "the motor stopped answering"},
    EventKindEntry{EventKind::online, "online", "an offline motor answers again (disabled, or still e-stopped)"},
    EventKindEntry{EventKind::enabled, "enabled", "the motor confirmed it is enabled"},
    EventKindEntry{EventKind::disabled, "disabled", "the motor is disabled (asked, a limit, a mode switch)"},
    EventKindEntry{EventKind::estop, "estop", "the e-stop: asked, a motor entered it, or it was released"},
    EventKindEntry{EventKind::state, "state", "another change of the motor's state (enabling, switching modes)"},
    EventKindEntry{EventKind::mode_switch, "mode_switch", "the motor's control mode changed, or failed to"},
    EventKindEntry{EventKind::position_limit, "position_limit", "the motor crossed or came back inside its limits"},
    EventKindEntry{EventKind::implausible_feedback, "implausible_feedback", "feedback the daemon does not believe"},
    EventKindEntry{EventKind::param_drift, "param_drift", "a parameter the daemon set reads back otherwise"},
    EventKindEntry{EventKind::duplicate_id, "duplicate_id", "more answers than requests: two motors share an id"},
    EventKindEntry{EventKind::wrong_protocol, "wrong_protocol",
                   "an offline motor answers in the other protocol (private or MIT) than its configuration's"},
    EventKindEntry{EventKind::config_drift, "config_drift",
                   "the motor's stored settings differ from the configuration"},
    EventKindEntry{EventKind::setup_failed, "setup_failed",
                   "the motor's start-up configuration failed, with why; enable is refused until a retry succeeds"},
    EventKindEntry{EventKind::bus, "bus", "the CAN bus: error passive, bus-off, restarted"},
    EventKindEntry{EventKind::rejected_command, "rejected_command", "a client's setpoint refused, with the reason"},
    EventKindEntry{EventKind::rejected_request, "rejected_request",
                   "a request of the daemon's own (a reload's) found its bus's queue full; kept, offered again"},
    EventKindEntry{EventKind::refused_request, "refused_request", "a client's request refused, with the reason"},
    EventKindEntry{EventKind::sequence_restart, "sequence_restart", "a command writer's sequence went back"},
    EventKindEntry{EventKind::audit, "audit", "an operation that changes a motor, with who asked"},
};

constexpr std::string_view event_kind_name(EventKind kind) noexcept { return core::name_in(kEventKinds, kind); }

}  // namespace robstride::dds
