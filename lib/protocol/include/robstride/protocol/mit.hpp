// SPDX-License-Identifier: Apache-2.0
// RobStride's "MIT protocol" (firmware protocol 2, reference §A12): standard 11-bit identifiers,
// Mini-Cheetah packing, special commands as FF FF FF FF FF FF x y. A motor speaks either it or the
// private 29-bit protocol (messages.hpp), never both; the switch needs a power cycle.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "robstride/protocol/can_frame.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/parameters.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::protocol::mit {

// Bits 10..8 of the identifier; bits 7..0 are the motor's CAN id (or, for a status reply, the host's).
enum class IdKind : std::uint8_t { special = 0, position = 1, velocity = 2, param_read = 3, param_write = 4 };

// Command 6's F_CMD: what the motor runs once enabled.
enum class RunMode : std::uint8_t { mit = 0, position = 1, velocity = 2 };

// ---- host → motor (all DLC 8) -------------------------------------------

struct Enable {  // command 1
  std::uint8_t motor_id = 0;
  friend bool operator==(const Enable&, const Enable&) = default;
};

struct Stop {  // command 2
  std::uint8_t motor_id = 0;
  friend bool operator==(const Stop&, const Stop&) = default;
};

// Command 3: t = kd·(v_set − v) + kp·(p_set − p) + torque, packed 16/12/12/12/12 bits.
struct Dynamic {
  std::uint8_t motor_id = 0;
  float position = 0;
  float velocity = 0;
  float kp = 0;
  float kd = 0;
  float torque = 0;
  friend bool operator==(const Dynamic&, const Dynamic&) = default;
};

struct SetZero {  // command 4; not in position mode
  std::uint8_t motor_id = 0;
  friend bool operator==(const SetZero&, const SetZero&) = default;
};

struct ClearFault {  // command 5 with F_CMD 0xFF
  std::uint8_t motor_id = 0;
  friend bool operator==(const ClearFault&, const ClearFault&) = default;
};

// Command 5 with any other F_CMD: the motor answers with its fault word.
struct ReadFault {
  std::uint8_t motor_id = 0;
  std::uint8_t selector = 0;  // never 0xFF (that clears)
  friend bool operator==(const ReadFault&, const ReadFault&) = default;
};

struct SetRunMode {  // command 6
  std::uint8_t motor_id = 0;
  RunMode mode = RunMode::mit;
  friend bool operator==(const SetRunMode&, const SetRunMode&) = default;
};

struct SetCanId {  // command 7; answered with the uid, from the new id
  std::uint8_t motor_id = 0;
  std::uint8_t new_id = 0;
  friend bool operator==(const SetCanId&, const SetCanId&) = default;
};

// Command 8: the protocol after the next power cycle. `…00 FD` (back to private) differs from a
// stop (`…FF FD`) in byte 6 only.
struct SetProtocol {
  std::uint8_t motor_id = 0;
  Protocol protocol = Protocol::private_can;
  friend bool operator==(const SetProtocol&, const SetProtocol&) = default;
};

struct SetHostId {  // command 9: the id status replies come from
  std::uint8_t motor_id = 0;
  std::uint8_t host_id = 0;
  friend bool operator==(const SetHostId&, const SetHostId&) = default;
};

struct PositionCommand {  // command 10, on 0x100 | motor: f32 LE target (rad), f32 LE speed (rad/s)
  std::uint8_t motor_id = 0;
  float position = 0;
  float speed = 0;
  friend bool operator==(const PositionCommand&, const PositionCommand&) = default;
};

struct VelocityCommand {  // command 11, on 0x200 | motor: f32 LE speed (rad/s), f32 LE current limit (A)
  std::uint8_t motor_id = 0;
  float velocity = 0;
  float current_limit = 0;
  friend bool operator==(const VelocityCommand&, const VelocityCommand&) = default;
};

struct Save {  // command 12
  std::uint8_t motor_id = 0;
  friend bool operator==(const Save&, const Save&) = default;
};

struct SetActiveReport {  // command 13
  std::uint8_t motor_id = 0;
  bool enable = false;
  friend bool operator==(const SetActiveReport&, const SetActiveReport&) = default;
};

struct ParamRead {  // command 14, on 0x300 | motor: the 0x70xx table
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  friend bool operator==(const ParamRead&, const ParamRead&) = default;
};

struct ParamWrite {  // command 15, on 0x400 | motor; the motor echoes it
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  ParamBytes value{};
  friend bool operator==(const ParamWrite&, const ParamWrite&) = default;
};

// ---- motor → host -------------------------------------------------------

// Response 1, from the host id. The Chinese manual packs mode, fault and warning flags and a
// 12-bit temperature ×10 into bytes 6–7; the English manual and the vendor's sample read bytes
// 6–7 as one 16-bit temperature ×10 (StatusLayout says which the decoder used).
struct Status {
  std::uint8_t host_id = 0;   // the frame's identifier
  std::uint8_t motor_id = 0;  // byte 0
  float position = 0;
  float velocity = 0;
  float torque = 0;
  float temperature = 0;  // °C
  bool has_flags = true;  // false: decoded as temperature16, so mode, fault and warning are unknown
  MotorMode mode = MotorMode::reset;
  bool fault = false;
  bool warning = false;
  friend bool operator==(const Status&, const Status&) = default;
};

enum class StatusLayout : std::uint8_t {
  flags_and_temperature12,  // Chinese manual: byte 6 bits 7–6 mode, 5 fault, 4 warning; 12-bit temperature
  temperature16,            // English manual, vendor sample: no flags (has_flags false)
};

// Response 2, from the motor's id: its 64-bit MCU uid (to set-id, protocol switch, set host id, save).
struct UidReply {
  std::uint8_t motor_id = 0;
  Uid uid{};
  friend bool operator==(const UidReply&, const UidReply&) = default;
};

// The answer to ReadFault, from the host id: bytes 1–4 the fault word (type-21 bits; bit 3 is
// over-voltage in the manual, a magnetic-encoder fault in the vendor sample), bytes 5–7 zero.
struct FaultStatus {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  std::uint32_t faults = 0;
  friend bool operator==(const FaultStatus&, const FaultStatus&) = default;
};

// The answer to ParamRead (value in bytes 4–7) or ParamWrite (the echo), on the request's id.
struct ParamReply {
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  ParamBytes value{};
  bool write_echo = false;
  friend bool operator==(const ParamReply&, const ParamReply&) = default;
};

using Message = std::variant<Enable, Stop, Dynamic, SetZero, ClearFault, ReadFault, SetRunMode, SetCanId, SetProtocol,
                             SetHostId, PositionCommand, VelocityCommand, Save, SetActiveReport, ParamRead, ParamWrite,
                             Status, UidReply, FaultStatus, ParamReply>;

enum class ErrorCode : std::uint8_t {
  extended_id,       // a 29-bit identifier: the private protocol's
  remote_frame,      // RTR frame
  wrong_dlc,         // detail: the DLC (every MIT-protocol frame has 8)
  unknown_id_kind,   // detail: bits 10..8 of the identifier (0–4 are defined)
  unknown_special,   // detail: bytes 6–7 of a FF…FF frame that name no command
  not_a_reply,       // detail: the identifier, which only hosts send to (position, velocity commands)
  bad_mode_state,    // detail: the undefined mode state (3) in byte 6 bits 7–6 of a status reply
  bad_argument,      // encode: detail: the value outside its enumeration
  no_equivalent,     // bridge: detail: the private-protocol message's communication type, which has no MIT frame
  non_finite_input,  // NaN or infinity in a float field (encode), or in a position or velocity command's
};

struct Error {
  ErrorCode code;
  std::uint32_t detail = 0;
  friend bool operator==(const Error&, const Error&) = default;
};

// A sentence for a person: what is wrong with the frame, with the value.
std::string describe(const Error& error);

// The message's name, as robstridectl prints it ("enable", "mit_command", "status", …), and the
// manual's command number (1–15; 0 for the replies).
std::string_view message_name(const Message& message);
int command_number(const Message& message);

using EncodeResult = Result<CanFrame, Error>;
using DecodeResult = Result<Message, Error>;

// Encodes any message as an 11-bit frame. Packed fields use `ranges` (the model's, as for the
// private protocol) and are clamped to them; f32 fields are sent as given. Non-finite floats are
// refused. Allocates nothing.
EncodeResult encode(const Message& message, const Ranges& ranges);

// A host→motor frame, as a motor (or the simulator) reads it: FF FF FF FF FF FF x y on the motor's
// id is a special command, anything else there is command 3 (the manual's rule, so a stray
// `…00 FD` is a protocol switch).
DecodeResult decode_request(const CanFrame& frame, const Ranges& ranges) noexcept;

// A motor→host frame, as the daemon reads it. On an identifier of kind 0, an id in `host_ids` is
// a status or fault reply (a fault reply's bytes 5–7 are zero), any other is a uid reply from that
// motor. Parameter ids (0x300/0x400 | motor) are replies.
DecodeResult decode_reply(const CanFrame& frame, const Ranges& ranges, std::span<const std::uint8_t> host_ids,
                          StatusLayout layout = StatusLayout::flags_and_temperature12) noexcept;

// The motor a motor→host frame is from, read before decoding it (decoding needs that motor's
// ranges): byte 0 of a status or fault reply (from a host id in `host_ids`), else bits 7..0.
std::uint8_t reply_motor_id(const CanFrame& frame, std::span<const std::uint8_t> host_ids) noexcept;

// The identifier of a frame to `motor_id`.
constexpr std::uint32_t request_id(IdKind kind, std::uint8_t motor_id) noexcept {
  return (static_cast<std::uint32_t>(kind) << 8) | motor_id;
}

}  // namespace robstride::protocol::mit
