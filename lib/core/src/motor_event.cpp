// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/motor_event.hpp"

#include <fmt/format.h>

#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

std::string_view lifecycle_name(Lifecycle lifecycle) noexcept {
  switch (lifecycle) {
    case Lifecycle::disabled:
      return "disabled";
    case Lifecycle::enabling:
      return "enabling";
    case Lifecycle::enabled:
      return "enabled";
    case Lifecycle::switching:
      return "switching";
    case Lifecycle::fault:
      return "fault";
    case Lifecycle::timeout:
      return "timeout";
    case Lifecycle::offline:
      return "offline";
    case Lifecycle::estop:
      return "estop";
  }
  return "unknown";
}

std::string_view reason_name(Reason reason) noexcept {
  switch (reason) {
    case Reason::requested:
      return "requested";
    case Reason::motor_confirmed:
      return "confirmed by the motor";
    case Reason::command_timeout:
      return "no fresh setpoint within command_timeout_ms";
    case Reason::setpoint_resumed:
      return "a fresh setpoint arrived";
    case Reason::fault_reported:
      return "the motor reported a fault";
    case Reason::fault_cleared:
      return "the fault was cleared";
    case Reason::missed_replies:
      return "no reply to 3 frames in a row, for 50 ms or more";
    case Reason::answered_again:
      return "the motor answered again";
    case Reason::left_run_mode:
      return "the motor left run mode by itself (its canTimeout or a reboot)";
    case Reason::estop:
      return "e-stop";
    case Reason::estop_released:
      return "e-stop released";
    case Reason::mode_switched:
      return "run_mode written and read back";
    case Reason::mode_switch_failed:
      return "run_mode did not read back after 3 attempts";
    case Reason::position_limit:
      return "the measured position left the position limits";
    case Reason::inside_limits:
      return "the measured position is back inside the position limits";
    case Reason::implausible_feedback:
      return "implausible feedback: replies jumped further than the motor can move";
    case Reason::param_drift:
      return "a parameter the daemon guards read back changed; written again";
    case Reason::duplicate_id:
      return "more replies than requests: two devices answer as this id";
    case Reason::wrong_protocol:
      return "the motor answers in another protocol than its configuration says";
  }
  return "unknown";
}

std::string describe(const MotorEvent& e) {
  std::string text =
      e.from == e.to ? fmt::format("{}: {}", lifecycle_name(e.to), reason_name(e.reason))
                     : fmt::format("{} -> {}: {}", lifecycle_name(e.from), lifecycle_name(e.to), reason_name(e.reason));
  switch (e.reason) {
    case Reason::mode_switch_failed:
      text += fmt::format(" (run_mode read back {})", e.run_mode_read);
      break;
    case Reason::position_limit:
      text += fmt::format(" (at {:.3f} rad, limit {:.3f})", e.value, e.expected);
      break;
    case Reason::implausible_feedback:
      text += fmt::format(" (last claimed {:.3f} rad)", e.value);
      break;
    case Reason::fault_reported:
      text += fmt::format(" ({}; type-2 bits 0x{:02X}, fault word 0x{:08X})",
                          protocol::fault_names(e.fault_bits, e.fault_word, e.model), e.fault_bits, e.fault_word);
      break;
    case Reason::wrong_protocol: {
      const bool mit = e.value == static_cast<float>(protocol::Protocol::mit);
      text += fmt::format(" (it answers in the {} protocol; set protocol: {} for it in the configuration)",
                          mit ? "MIT" : "private", mit ? "mit" : "private");
      break;
    }
    case Reason::param_drift: {
      const protocol::ParamInfo* info = protocol::find_parameter(e.param);
      text += fmt::format(" ({} read {}, the daemon set {})",
                          info != nullptr ? info->name : std::string_view("parameter"), e.value, e.expected);
      break;
    }
    default:
      break;
  }
  return text;
}

}  // namespace robstride::core
