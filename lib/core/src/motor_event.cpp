#include "robstride/core/motor_event.hpp"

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
  }
  return "unknown";
}

}  // namespace robstride::core
