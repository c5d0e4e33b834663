// SPDX-License-Identifier: Apache-2.0
#pragma once

// The wire values of the IDL's enumerations (its *_Constants modules) and the
// core's enums, mapped by explicit tables in both directions: adding or
// reordering a C++ enumerator can never renumber the public protocol. The
// static_asserts at the end check that every mapping is the other's inverse.

#include <robstride_msgs.h>

#include <cstdint>
#include <optional>

#include "robstride/core/admin.hpp"
#include "robstride/core/motor_event.hpp"
#include "robstride/core/setpoint.hpp"

namespace robstride::dds::wire {

inline constexpr std::uint8_t kOpEstop = robstride_msgs_msg_dds__Request_Constants_OP_ESTOP;
inline constexpr std::uint8_t kOpEstopRelease = robstride_msgs_msg_dds__Request_Constants_OP_ESTOP_RELEASE;
inline constexpr std::uint8_t kStatusBusy = robstride_msgs_msg_dds__Reply_Constants_BUSY;
// What to_wire gives an operation that never travels (the daemon's own configure and set_limits).
inline constexpr std::uint8_t kNoOp = 0xFF;

constexpr std::uint8_t to_wire(core::AdminOp op) noexcept {
  switch (op) {
    case core::AdminOp::read_param:
      return robstride_msgs_msg_dds__Request_Constants_OP_PARAM_GET;
    case core::AdminOp::write_param:
      return robstride_msgs_msg_dds__Request_Constants_OP_PARAM_SET;
    case core::AdminOp::zero:
      return robstride_msgs_msg_dds__Request_Constants_OP_ZERO;
    case core::AdminOp::save:
      return robstride_msgs_msg_dds__Request_Constants_OP_SAVE;
    case core::AdminOp::enable:
      return robstride_msgs_msg_dds__Request_Constants_OP_ENABLE;
    case core::AdminOp::disable:
      return robstride_msgs_msg_dds__Request_Constants_OP_DISABLE;
    case core::AdminOp::clear_fault:
      return robstride_msgs_msg_dds__Request_Constants_OP_CLEAR_FAULT;
    case core::AdminOp::set_mode:
      return robstride_msgs_msg_dds__Request_Constants_OP_SET_MODE;
    case core::AdminOp::set_id:
      return robstride_msgs_msg_dds__Request_Constants_OP_SET_ID;
    case core::AdminOp::version:
      return robstride_msgs_msg_dds__Request_Constants_OP_VERSION;
    case core::AdminOp::scan:
      return robstride_msgs_msg_dds__Request_Constants_OP_SCAN;
    case core::AdminOp::set_protocol:
      return robstride_msgs_msg_dds__Request_Constants_OP_SET_PROTOCOL;
    case core::AdminOp::configure:
    case core::AdminOp::set_limits:
      break;
  }
  return kNoOp;
}

// The admin operation a Request_.op names; nothing for e-stop ops and unknown values.
constexpr std::optional<core::AdminOp> admin_op(std::uint8_t op) noexcept {
  switch (op) {
    case robstride_msgs_msg_dds__Request_Constants_OP_PARAM_GET:
      return core::AdminOp::read_param;
    case robstride_msgs_msg_dds__Request_Constants_OP_PARAM_SET:
      return core::AdminOp::write_param;
    case robstride_msgs_msg_dds__Request_Constants_OP_ZERO:
      return core::AdminOp::zero;
    case robstride_msgs_msg_dds__Request_Constants_OP_SAVE:
      return core::AdminOp::save;
    case robstride_msgs_msg_dds__Request_Constants_OP_ENABLE:
      return core::AdminOp::enable;
    case robstride_msgs_msg_dds__Request_Constants_OP_DISABLE:
      return core::AdminOp::disable;
    case robstride_msgs_msg_dds__Request_Constants_OP_CLEAR_FAULT:
      return core::AdminOp::clear_fault;
    case robstride_msgs_msg_dds__Request_Constants_OP_SET_MODE:
      return core::AdminOp::set_mode;
    case robstride_msgs_msg_dds__Request_Constants_OP_SET_ID:
      return core::AdminOp::set_id;
    case robstride_msgs_msg_dds__Request_Constants_OP_VERSION:
      return core::AdminOp::version;
    case robstride_msgs_msg_dds__Request_Constants_OP_SCAN:
      return core::AdminOp::scan;
    case robstride_msgs_msg_dds__Request_Constants_OP_SET_PROTOCOL:
      return core::AdminOp::set_protocol;
    default:
      return std::nullopt;
  }
}

constexpr std::uint8_t to_wire(core::ControlMode mode) noexcept {
  switch (mode) {
    case core::ControlMode::mit:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_MIT;
    case core::ControlMode::position:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_POSITION;
    case core::ControlMode::velocity:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_VELOCITY;
    case core::ControlMode::current:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_CURRENT;
    case core::ControlMode::damp:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_DAMP;
    case core::ControlMode::hold:
      return robstride_msgs_msg_dds__MotorState_Constants_MODE_HOLD;
  }
  return robstride_msgs_msg_dds__MotorState_Constants_MODE_DAMP;
}

constexpr std::optional<core::ControlMode> control_mode(std::uint8_t mode) noexcept {
  switch (mode) {
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_MIT:
      return core::ControlMode::mit;
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_POSITION:
      return core::ControlMode::position;
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_VELOCITY:
      return core::ControlMode::velocity;
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_CURRENT:
      return core::ControlMode::current;
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_DAMP:
      return core::ControlMode::damp;
    case robstride_msgs_msg_dds__MotorState_Constants_MODE_HOLD:
      return core::ControlMode::hold;
    default:
      return std::nullopt;
  }
}

constexpr std::uint8_t to_wire(protocol::Protocol protocol) noexcept {
  return protocol == protocol::Protocol::mit ? robstride_msgs_msg_dds__Request_Constants_PROTOCOL_MIT
                                             : robstride_msgs_msg_dds__Request_Constants_PROTOCOL_PRIVATE;
}

// The protocols a client may ask a motor to switch to (CANopen is not one: nothing here speaks it).
constexpr std::optional<protocol::Protocol> motor_protocol(std::uint8_t protocol) noexcept {
  switch (protocol) {
    case robstride_msgs_msg_dds__Request_Constants_PROTOCOL_PRIVATE:
      return protocol::Protocol::private_can;
    case robstride_msgs_msg_dds__Request_Constants_PROTOCOL_MIT:
      return protocol::Protocol::mit;
    default:
      return std::nullopt;
  }
}

constexpr std::uint8_t to_wire(core::ScanProtocols protocols) noexcept {
  switch (protocols) {
    case core::ScanProtocols::both:
      return robstride_msgs_msg_dds__Request_Constants_SCAN_BOTH;
    case core::ScanProtocols::private_only:
      return robstride_msgs_msg_dds__Request_Constants_SCAN_PRIVATE_ONLY;
    case core::ScanProtocols::mit_only:
      return robstride_msgs_msg_dds__Request_Constants_SCAN_MIT_ONLY;
  }
  return robstride_msgs_msg_dds__Request_Constants_SCAN_BOTH;
}

constexpr std::optional<core::ScanProtocols> scan_protocols(std::uint8_t protocols) noexcept {
  switch (protocols) {
    case robstride_msgs_msg_dds__Request_Constants_SCAN_BOTH:
      return core::ScanProtocols::both;
    case robstride_msgs_msg_dds__Request_Constants_SCAN_PRIVATE_ONLY:
      return core::ScanProtocols::private_only;
    case robstride_msgs_msg_dds__Request_Constants_SCAN_MIT_ONLY:
      return core::ScanProtocols::mit_only;
    default:
      return std::nullopt;
  }
}

constexpr std::uint8_t to_wire(core::Lifecycle lifecycle) noexcept {
  switch (lifecycle) {
    case core::Lifecycle::disabled:
      return robstride_msgs_msg_dds__MotorState_Constants_DISABLED;
    case core::Lifecycle::enabling:
      return robstride_msgs_msg_dds__MotorState_Constants_ENABLING;
    case core::Lifecycle::enabled:
      return robstride_msgs_msg_dds__MotorState_Constants_ENABLED;
    case core::Lifecycle::switching:
      return robstride_msgs_msg_dds__MotorState_Constants_SWITCHING;
    case core::Lifecycle::fault:
      return robstride_msgs_msg_dds__MotorState_Constants_FAULT;
    case core::Lifecycle::timeout:
      return robstride_msgs_msg_dds__MotorState_Constants_TIMEOUT;
    case core::Lifecycle::offline:
      return robstride_msgs_msg_dds__MotorState_Constants_OFFLINE;
    case core::Lifecycle::estop:
      return robstride_msgs_msg_dds__MotorState_Constants_ESTOP;
  }
  return robstride_msgs_msg_dds__MotorState_Constants_FAULT;
}

constexpr std::optional<core::Lifecycle> lifecycle(std::uint8_t lifecycle) noexcept {
  switch (lifecycle) {
    case robstride_msgs_msg_dds__MotorState_Constants_DISABLED:
      return core::Lifecycle::disabled;
    case robstride_msgs_msg_dds__MotorState_Constants_ENABLING:
      return core::Lifecycle::enabling;
    case robstride_msgs_msg_dds__MotorState_Constants_ENABLED:
      return core::Lifecycle::enabled;
    case robstride_msgs_msg_dds__MotorState_Constants_SWITCHING:
      return core::Lifecycle::switching;
    case robstride_msgs_msg_dds__MotorState_Constants_FAULT:
      return core::Lifecycle::fault;
    case robstride_msgs_msg_dds__MotorState_Constants_TIMEOUT:
      return core::Lifecycle::timeout;
    case robstride_msgs_msg_dds__MotorState_Constants_OFFLINE:
      return core::Lifecycle::offline;
    case robstride_msgs_msg_dds__MotorState_Constants_ESTOP:
      return core::Lifecycle::estop;
    default:
      return std::nullopt;
  }
}

constexpr std::uint8_t to_wire(core::AdminStatus status) noexcept {
  switch (status) {
    case core::AdminStatus::ok:
      return robstride_msgs_msg_dds__Reply_Constants_OK;
    case core::AdminStatus::timeout:
      return robstride_msgs_msg_dds__Reply_Constants_TIMEOUT;
    case core::AdminStatus::rejected:
      return robstride_msgs_msg_dds__Reply_Constants_REJECTED;
    case core::AdminStatus::motor_error:
      return robstride_msgs_msg_dds__Reply_Constants_MOTOR_ERROR;
    case core::AdminStatus::progress:
      return robstride_msgs_msg_dds__Reply_Constants_PROGRESS;
    case core::AdminStatus::busy:
      return robstride_msgs_msg_dds__Reply_Constants_BUSY;
  }
  return robstride_msgs_msg_dds__Reply_Constants_REJECTED;
}

constexpr std::optional<core::AdminStatus> admin_status(std::uint8_t status) noexcept {
  switch (status) {
    case robstride_msgs_msg_dds__Reply_Constants_OK:
      return core::AdminStatus::ok;
    case robstride_msgs_msg_dds__Reply_Constants_TIMEOUT:
      return core::AdminStatus::timeout;
    case robstride_msgs_msg_dds__Reply_Constants_REJECTED:
      return core::AdminStatus::rejected;
    case robstride_msgs_msg_dds__Reply_Constants_MOTOR_ERROR:
      return core::AdminStatus::motor_error;
    case robstride_msgs_msg_dds__Reply_Constants_PROGRESS:
      return core::AdminStatus::progress;
    case robstride_msgs_msg_dds__Reply_Constants_BUSY:
      return core::AdminStatus::busy;
    default:
      return std::nullopt;
  }
}

namespace check {
// Every wire value that maps to an enumerator maps back to itself, and the other way round.
template <typename FromWire>
constexpr bool inverse(FromWire from_wire) {
  for (int w = 0; w < 256; ++w) {
    const auto value = from_wire(static_cast<std::uint8_t>(w));
    if (value && to_wire(*value) != w) {
      return false;
    }
  }
  return true;
}
constexpr bool every_op_travels() {
  for (const auto op :
       {core::AdminOp::read_param, core::AdminOp::write_param, core::AdminOp::zero, core::AdminOp::save,
        core::AdminOp::enable, core::AdminOp::disable, core::AdminOp::clear_fault, core::AdminOp::set_mode,
        core::AdminOp::set_id, core::AdminOp::version, core::AdminOp::scan, core::AdminOp::set_protocol}) {
    if (admin_op(to_wire(op)) != op) {
      return false;
    }
  }
  return true;
}
}  // namespace check

static_assert(check::inverse(admin_op));
static_assert(check::inverse(control_mode));
static_assert(check::inverse(lifecycle));
static_assert(check::inverse(admin_status));
static_assert(check::inverse(motor_protocol));
static_assert(check::inverse(scan_protocols));
static_assert(check::every_op_travels());
static_assert(!admin_op(kOpEstop) && !admin_op(kOpEstopRelease));

}  // namespace robstride::dds::wire
