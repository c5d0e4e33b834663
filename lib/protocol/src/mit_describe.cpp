// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>

#include "robstride/protocol/mit.hpp"

namespace robstride::protocol::mit {

std::string describe(const Error& error) {
  switch (error.code) {
    case ErrorCode::extended_id:
      return fmt::format(
          "identifier 0x{:08X} is 29-bit: the MIT protocol uses 11-bit ones (this is the private protocol's)",
          error.detail);
    case ErrorCode::remote_frame:
      return fmt::format("identifier 0x{:03X} is a remote (RTR) frame, which the MIT protocol never uses",
                         error.detail);
    case ErrorCode::wrong_dlc:
      return fmt::format("DLC {}: every MIT-protocol frame has 8 data bytes", error.detail);
    case ErrorCode::unknown_id_kind:
      return fmt::format(
          "identifier kind {} (bits 10..8) names no MIT-protocol frame: 0 special and MIT commands, 1 position, 2 "
          "velocity, 3 parameter read, 4 parameter write",
          error.detail);
    case ErrorCode::unknown_special:
      return fmt::format("FF FF FF FF FF FF {:02X} {:02X} is no MIT-protocol special command", error.detail >> 8,
                         error.detail & 0xFF);
    case ErrorCode::not_a_reply:
      return fmt::format("identifier 0x{:03X} carries a command to a motor, not a reply", error.detail);
    case ErrorCode::bad_mode_state:
      return fmt::format("mode state {} in a status reply is undefined (0 reset, 1 calibration, 2 run)", error.detail);
    case ErrorCode::bad_argument:
      return fmt::format("value {} is outside the command's choices", error.detail);
    case ErrorCode::no_equivalent:
      return fmt::format(
          "private-protocol type {} (or this parameter write) has no MIT-protocol frame: "
          "switch the motor to the private protocol for it",
          error.detail);
    case ErrorCode::non_finite_input:
      return "a float field is NaN or infinite: it has no safe meaning for a motor";
  }
  return "unknown MIT-protocol error";
}

namespace {

struct Naming {
  std::string_view name;
  int command;
};

struct NameOf {
  Naming operator()(const Enable&) const noexcept { return {"enable", 1}; }
  Naming operator()(const Stop&) const noexcept { return {"stop", 2}; }
  Naming operator()(const Dynamic&) const noexcept { return {"mit_command", 3}; }
  Naming operator()(const SetZero&) const noexcept { return {"set_zero", 4}; }
  Naming operator()(const ClearFault&) const noexcept { return {"clear_fault", 5}; }
  Naming operator()(const ReadFault&) const noexcept { return {"read_fault", 5}; }
  Naming operator()(const SetRunMode&) const noexcept { return {"set_run_mode", 6}; }
  Naming operator()(const SetCanId&) const noexcept { return {"set_can_id", 7}; }
  Naming operator()(const SetProtocol&) const noexcept { return {"set_protocol", 8}; }
  Naming operator()(const SetHostId&) const noexcept { return {"set_host_id", 9}; }
  Naming operator()(const PositionCommand&) const noexcept { return {"position_command", 10}; }
  Naming operator()(const VelocityCommand&) const noexcept { return {"velocity_command", 11}; }
  Naming operator()(const Save&) const noexcept { return {"save", 12}; }
  Naming operator()(const SetActiveReport&) const noexcept { return {"set_active_report", 13}; }
  Naming operator()(const ParamRead&) const noexcept { return {"param_read", 14}; }
  Naming operator()(const ParamWrite&) const noexcept { return {"param_write", 15}; }
  Naming operator()(const Status&) const noexcept { return {"status", 0}; }
  Naming operator()(const UidReply&) const noexcept { return {"uid_reply", 0}; }
  Naming operator()(const FaultStatus&) const noexcept { return {"fault_status", 0}; }
  Naming operator()(const ParamReply& m) const noexcept {
    return {m.write_echo ? std::string_view("param_write_echo") : std::string_view("param_read_reply"), 0};
  }
};

}  // namespace

std::string_view message_name(const Message& message) { return std::visit(NameOf{}, message).name; }

int command_number(const Message& message) { return std::visit(NameOf{}, message).command; }

}  // namespace robstride::protocol::mit
