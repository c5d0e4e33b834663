// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "robstride/core/setpoint.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

// The operations a client (or the daemon itself) can ask a bus for, besides setpoints.
enum class AdminOp : std::uint8_t {
  read_param,
  write_param,  // + verify by read-back, + store (type 22)
  zero,         // type 6, then zero_sta = 1, + store
  save,         // type 22
  enable,
  disable,
  clear_fault,
  set_mode,
  set_id,        // type 7
  version,       // type 4 with 0xC4
  scan,          // type 0 to each id × host id, and an MIT-protocol parameter read to each id
  configure,     // start-up: canTimeout, params (drift reported), run_mode; by the daemon itself
  set_limits,    // a reloaded configuration: limits, command timeout and timeout action, at once; by the daemon
  set_protocol,  // type 25 (MIT command 8): the protocol after the next power cycle
};

// Which protocols a scan probes in.
enum class ScanProtocols : std::uint8_t { both, private_only, mit_only };

std::string_view admin_op_name(AdminOp op) noexcept;

// Fixed-size, so it crosses to the bus thread without allocating.
struct AdminRequest {
  std::uint64_t tag = 0;    // the submitter's correlation key, returned in the result
  std::uint64_t order = 0;  // the request's place among its bus's requests (AdminSubmitter::reserve_order)
  AdminOp op = AdminOp::read_param;
  std::uint8_t motor = 0;  // index on the bus (not the CAN id)
  std::uint16_t param = 0;
  double value = 0;
  bool verify = false;
  bool store = false;
  std::uint8_t new_id = 0;
  ControlMode mode = ControlMode::mit;
  protocol::Protocol protocol = protocol::Protocol::private_can;  // set_protocol: private_can or mit
  ScanProtocols scan_protocols = ScanProtocols::both;
  std::uint8_t scan_first = 1;
  std::uint8_t scan_last = 127;
  std::array<std::uint8_t, 8> host_ids{0xFD};
  std::uint8_t host_id_count = 1;
  // set_limits
  MotorLimits limits{};
  int command_timeout_ms = 100;
  TimeoutAction on_timeout = TimeoutAction::damp;
  float damp_kd = 1.0F;  // follows limits.kd when that is lower
};

enum class AdminStatus : std::uint8_t {
  ok,
  timeout,      // the motor did not answer in time, after the retries
  rejected,     // not attempted: the detail says why
  motor_error,  // the motor answered, and the answer is a failure
  progress,     // not the end: a scan's progress
  busy,         // not attempted now: a limit (detail) says when it may be
};

std::string_view admin_status_name(AdminStatus status) noexcept;

enum class AdminDetail : std::uint8_t {
  none,
  unknown_motor,
  unknown_parameter,
  invalid_value,    // param_error says how
  owned_by_daemon,  // run_mode, the refs, canTimeout: the daemon sets them (docs/safety.md)
  invalid_id,       // set_id: outside 1..127 or taken on this bus
  id_answered,      // set_id: a device the configuration does not list answers at the new id
  uid_mismatch,     // set_id: the answer from the new id carries another device's uid
  id_not_moved,     // set_id: the motor still answers at its old id: it did not take the new one
  id_ignored,       // set_id: no answer from the new id, and the motor still answers at its old one
  id_lost,          // set_id: no answer from the new id, and none from the old one: scan for it
  id_found_late,    // set_id, ok: its answer was lost, but the motor answered at the new id afterwards
  motor_offline,
  motor_enabled,  // zero, save, set_id need a disabled motor
  motor_fault,
  estop_active,
  not_configured,
  read_failed,      // the type-17 reply carried a failure status
  verify_mismatch,  // the read-back differs from what was written
  no_reply,
  mode_switch_failed,
  fault_persists,         // the motor still reports a fault after the clear
  config_drift,           // configure: the motor's value differed from the config (then written)
  queue_full,             // the bus had too many requests waiting
  beyond_limit,           // a limit parameter above the configured limit (expected holds the limit)
  set_by_config,          // the configuration's `params` set this parameter on this motor
  flash_wear_guard,       // busy: a store too soon after the last, or the hour's budget spent (retry_in_ms)
  superseded,             // an enable asked before a disable or e-stop that came first: not carried out
  not_in_mit_protocol,    // the motor speaks the MIT protocol, which has no frame for this
  zero_in_position_mode,  // an MIT-protocol motor ignores a zero in position mode
};

std::string_view admin_detail_text(AdminDetail detail) noexcept;

struct ScanFound {
  std::uint8_t id = 0;
  std::uint8_t host_id = 0;  // the host id it answered (private protocol)
  protocol::Uid uid{};       // private protocol; the MIT protocol has no harmless request for it
  protocol::Protocol protocol = protocol::Protocol::private_can;
};

struct AdminResult {
  std::uint64_t tag = 0;
  AdminOp op = AdminOp::read_param;
  AdminStatus status = AdminStatus::ok;
  AdminDetail detail = AdminDetail::none;
  std::uint8_t motor = 0;
  std::uint16_t param = 0;
  protocol::ParamValueError param_error = protocol::ParamValueError::not_finite;
  double value =
      0;  // read: the value; write: the value written (read back when verified); mismatch, drift: the motor's
  bool verified = false;       // write: the value was read back and matched
  bool stored = false;         // write, zero: the operation ended with a store to flash
  bool stopped_first = false;  // zero, set-id, a zero-frame write on a motor of unknown state: stopped first
  double expected = 0;         // verify mismatch, drift: the value asked for
  bool has_range = false;      // invalid value out of range: the range of the parameter on this motor
  double range_min = 0;
  double range_max = 0;
  protocol::FirmwareVersion version;
  std::uint8_t new_id = 0;
  protocol::Protocol protocol = protocol::Protocol::private_can;  // set_protocol: the protocol asked for
  protocol::Uid uid{};            // set_id: the motor's uid, read from it before the change
  std::uint32_t retry_in_ms = 0;  // configure that timed out: when it is tried again; busy: when it may be
  std::uint16_t probed = 0;       // scan: probes sent so far
  std::uint16_t to_probe = 0;
  std::uint8_t found_count = 0;
  std::array<ScanFound, 127> found{};
};

// "loc_kp read back 30, expected 40" and the like, for logs and replies.
std::string describe(const AdminResult& result, std::string_view motor_name);

}  // namespace robstride::core
