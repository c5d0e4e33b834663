// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/admin.hpp"

#include <fmt/format.h>

#include "robstride/core/param_policy.hpp"

namespace robstride::core {

namespace rp = protocol;

std::string_view admin_op_name(AdminOp op) noexcept {
  switch (op) {
    case AdminOp::read_param:
      return "param get";
    case AdminOp::write_param:
      return "param set";
    case AdminOp::zero:
      return "zero";
    case AdminOp::save:
      return "save";
    case AdminOp::enable:
      return "enable";
    case AdminOp::disable:
      return "disable";
    case AdminOp::clear_fault:
      return "clear-fault";
    case AdminOp::set_mode:
      return "set-mode";
    case AdminOp::set_id:
      return "set-id";
    case AdminOp::version:
      return "version";
    case AdminOp::scan:
      return "scan";
    case AdminOp::set_protocol:
      return "set-protocol";
    case AdminOp::configure:
      return "configure";
    case AdminOp::set_limits:
      return "set-limits";
  }
  return "unknown";
}

std::string_view admin_status_name(AdminStatus status) noexcept {
  switch (status) {
    case AdminStatus::ok:
      return "ok";
    case AdminStatus::timeout:
      return "timeout";
    case AdminStatus::rejected:
      return "rejected";
    case AdminStatus::motor_error:
      return "motor error";
    case AdminStatus::progress:
      return "progress";
    case AdminStatus::busy:
      return "busy";
  }
  return "unknown";
}

std::string_view admin_detail_text(AdminDetail detail) noexcept {
  switch (detail) {
    case AdminDetail::none:
      return "";
    case AdminDetail::unknown_motor:
      return "no such motor on this bus";
    case AdminDetail::unknown_parameter:
      return "no such parameter (see `robstridectl param list`)";
    case AdminDetail::invalid_value:
      return "the value does not fit the parameter";
    case AdminDetail::owned_by_daemon:
      return "the daemon sets this parameter itself";
    case AdminDetail::invalid_id:
      return "ids must be 1..127 and not taken on this bus";
    case AdminDetail::id_answered:
      return "another device already answers at that id; pick a free one (robstridectl scan lists the ids in use)";
    case AdminDetail::uid_mismatch:
      return "the answer from the new id came from another device (not the motor's uid); nothing changed";
    case AdminDetail::id_not_moved:
      return "the motor still answers at its old id; nothing changed";
    case AdminDetail::id_ignored:
      return "the motor did not answer from the new id and still answers at its old one; nothing changed";
    case AdminDetail::id_lost:
      return "no answer from the new id, and none from the old one: the motor may have moved without answering, or "
             "lost power; robstridectl scan finds it";
    case AdminDetail::id_found_late:
      return "its answer to the set-id was lost; the motor answered at the new id afterwards, with its own uid";
    case AdminDetail::motor_offline:
      return "the motor is offline: it stopped answering (check its power and wiring; when every motor of the bus is "
             "offline, the bus, its adapter or the host)";
    case AdminDetail::motor_enabled:
      return "the motor is enabled; disable it first";
    case AdminDetail::motor_fault:
      return "the motor has a fault; clear-fault first";
    case AdminDetail::estop_active:
      return "the e-stop is active; release it first";
    case AdminDetail::not_configured:
      return "the motor's start-up configuration has not been applied, or failed (robstridectl status and its "
             "setup_failed event say why)";
    case AdminDetail::read_failed:
      return "the motor answered that it cannot read this parameter";
    case AdminDetail::verify_mismatch:
      return "the value read back differs from the value written";
    case AdminDetail::no_reply:
      return "no answer from the motor after 3 attempts";
    case AdminDetail::mode_switch_failed:
      return "run_mode did not read back after 3 attempts; the motor stays disabled";
    case AdminDetail::fault_persists:
      return "the motor still reports the fault after the clear; remove its cause";
    case AdminDetail::config_drift:
      return "the motor's value differed from the configuration";
    case AdminDetail::queue_full:
      return "too many requests waiting for this bus; try again";
    case AdminDetail::beyond_limit:
      return "the value is above the motor's configured limit";
    case AdminDetail::set_by_config:
      return "this motor's params in the configuration set it; change it there, then restart";
    case AdminDetail::flash_wear_guard:
      return "flash-wear guard: stores are limited per motor (store_min_interval_ms, stores_per_hour)";
    case AdminDetail::superseded:
      return "a later disable or e-stop of this motor came first; not carried out (ask again to enable)";
    case AdminDetail::not_in_mit_protocol:
      return "the motor speaks the MIT protocol, which has no frame for this (firmware version, set-id, current "
             "mode): switch it to the private protocol for it (robstridectl set-protocol MOTOR private)";
    case AdminDetail::zero_in_position_mode:
      return "the MIT protocol ignores a zero in position mode: set mode mit or velocity first, then zero";
  }
  return "";
}

namespace {

std::string_view limit_key_of(std::uint16_t param) noexcept {
  switch (param) {
    case rp::param_index::limit_cur:
      return "limits.current";
    case rp::param_index::limit_torque:
      return "limits.torque";
    default:
      break;
  }
  return "limits.velocity";
}

}  // namespace

std::string describe(const AdminResult& r, std::string_view motor_name) {
  const rp::ParamInfo* info = rp::find_parameter(r.param);
  const std::string param =
      info != nullptr ? fmt::format("{} (0x{:04X})", info->name, r.param) : fmt::format("0x{:04X}", r.param);
  std::string text = fmt::format("{} {}: {}", admin_op_name(r.op), motor_name, admin_status_name(r.status));
  switch (r.detail) {
    case AdminDetail::none:
    case AdminDetail::id_found_late:  // said with the outcome, below
      break;
    case AdminDetail::verify_mismatch:
      text +=
          fmt::format(": {} read back {}, expected {}", param, rp::format_value(r.value), rp::format_value(r.expected));
      break;
    case AdminDetail::config_drift:
      return fmt::format("{}: config drift: {} was {} on the motor, the configuration says {}; writing it", motor_name,
                         param, rp::format_value(r.value), rp::format_value(r.expected));
    case AdminDetail::invalid_value:
      text += fmt::format(": {} {}: {} {}", param, admin_detail_text(r.detail), rp::format_value(r.value),
                          rp::describe(r.param_error));
      if (r.has_range) {
        text += fmt::format(" (range {})", rp::format_range(rp::ValueRange{r.range_min, r.range_max},
                                                            info != nullptr ? info->unit : std::string_view()));
      }
      break;
    case AdminDetail::owned_by_daemon:
      text += fmt::format(": {} is not writable here: {}", param, owner_of(r.param));
      break;
    case AdminDetail::beyond_limit:
      text += fmt::format(": {} {} is above the configured limit {} ({} in the configuration)", param,
                          rp::format_value(r.value), rp::format_value(r.expected), limit_key_of(r.param));
      break;
    case AdminDetail::flash_wear_guard:
      return fmt::format("{} {}: busy: flash-wear guard, next store allowed in {} s", admin_op_name(r.op), motor_name,
                         (r.retry_in_ms + 999) / 1000);
    case AdminDetail::id_answered:
      text += fmt::format(
          ": another device already answers at id {}; pick a free one (robstridectl scan lists the "
          "ids in use)",
          r.new_id);
      break;
    case AdminDetail::uid_mismatch:
      text += fmt::format(
          ": the answer from id {} carries another device's uid, not the motor's: a second node may be forging it; "
          "nothing changed, the motor keeps its id",
          r.new_id);
      break;
    case AdminDetail::id_not_moved:
      text += fmt::format(
          ": the motor at its old id still answers, so the answer from id {} was not its own (another node "
          "answered for it); nothing changed, the motor keeps its id",
          r.new_id);
      break;
    case AdminDetail::id_ignored:
      text += fmt::format(
          ": no answer from id {}, and the motor still answers at its old id: it ignored the set-id; nothing "
          "changed, the motor keeps its id",
          r.new_id);
      break;
    case AdminDetail::id_lost:
      text += fmt::format(
          ": no answer from id {0}, also asked again later, and none from its old id either: the motor may have "
          "moved without answering, or lost power. Look for it with robstridectl scan BUS --start-id {0} --end-id {0} "
          "(or the whole bus) and candump on the interface; the daemon keeps the old id until then",
          r.new_id);
      break;
    case AdminDetail::set_by_config:
    case AdminDetail::read_failed:
    case AdminDetail::unknown_parameter:
      text += fmt::format(": {}: {}", param, admin_detail_text(r.detail));
      break;
    default:
      text += fmt::format(": {}", admin_detail_text(r.detail));
      break;
  }
  if (r.status == AdminStatus::ok) {
    switch (r.op) {
      case AdminOp::read_param:
        text += fmt::format(": {} = {}", param, rp::format_value(r.value));
        break;
      case AdminOp::write_param:
        text += fmt::format(": {} = {}{}{}", param, rp::format_value(r.value),
                            r.verified ? ", read back" : " (not read back)",
                            r.stored ? ", stored to flash" : " (in RAM until a save)");
        break;
      case AdminOp::zero:
        text += fmt::format(": the position here is 0; zero_sta = 1 (positions read -π..π){}",
                            r.stored ? ", stored to flash" : " (in RAM until a save)");
        break;
      case AdminOp::version:
        text += fmt::format(": firmware {}.{}.{}.{}", r.version.parts[0], r.version.parts[1], r.version.parts[2],
                            r.version.parts[3]);
        break;
      case AdminOp::set_id:
        text += fmt::format(
            ": the motor now answers as id {0}; a running daemon follows it there, but give it id {0} in the "
            "configuration before the daemon restarts",
            r.new_id);
        if (r.detail == AdminDetail::id_found_late) {
          text += fmt::format(" ({})", admin_detail_text(r.detail));
        }
        break;
      case AdminOp::scan:
        text += fmt::format(": {} motor(s) found in {} probes", r.found_count, r.probed);
        break;
      case AdminOp::set_protocol: {
        const bool to_mit = r.protocol == rp::Protocol::mit;
        text += fmt::format(
            ": the motor speaks the {} protocol after its next power cycle, and not before; then set protocol: {} for "
            "{} in the configuration. The way back: robstridectl set-protocol {} {} --confirm, then another power "
            "cycle",
            to_mit ? "MIT" : "private", to_mit ? "mit" : "private", motor_name, motor_name, to_mit ? "private" : "mit");
        break;
      }
      default:
        break;
    }
  }
  if (r.stopped_first) {
    text += "; the motor was stopped (disabled) first, in case it was running";
  }
  if (r.retry_in_ms > 0) {
    text += fmt::format("; trying again in {} ms", r.retry_in_ms);
  } else if (r.op == AdminOp::configure && r.status != AdminStatus::ok && r.status != AdminStatus::progress) {
    text += "; not tried again until a clear-fault, an enable or a reload of the configuration (fix the cause first)";
  }
  return text;
}

}  // namespace robstride::core
