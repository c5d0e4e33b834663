// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "robstride/protocol/can_frame.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::protocol {

enum class CodecErrorCode : std::uint8_t {
  standard_id,       // 11-bit identifier; the private protocol uses 29-bit ones
  remote_frame,      // RTR frame
  wrong_dlc,         // detail: the frame's DLC (every private-protocol frame has 8)
  id_out_of_range,   // detail: the identifier (more than 29 bits)
  unknown_type,      // detail: the communication type
  not_a_request,     // detail: the type, which only motors send
  not_a_reply,       // detail: the type, which only hosts send
  bad_payload,       // detail: the type whose payload does not match its layout
  bad_mode_state,    // detail: the undefined mode-state value in bits 23..22
  non_finite_input,  // encode: NaN or infinity in a float field
  bad_argument,      // encode: detail: the value outside its enumeration
  not_private,       // encode: a message the private protocol has no frame for (ParamWriteEcho)
};

struct CodecError {
  CodecErrorCode code;
  std::uint32_t detail = 0;
  friend bool operator==(const CodecError&, const CodecError&) = default;
};

// A sentence for a person: what is wrong with the frame, with the value.
std::string describe(const CodecError& error);

using EncodeResult = Result<CanFrame, CodecError>;
using DecodeResult = Result<Message, CodecError>;

// Encodes any message; scaled fields use `ranges`, clamped to them. Non-finite
// floats are refused rather than clamped: a NaN setpoint has no safe meaning.
// Allocates nothing; not noexcept only because std::visit may throw on a
// valueless variant, which the codec never creates.
EncodeResult encode(const Message& message, const Ranges& ranges);

// Decodes a host→motor frame (what a motor, or the simulator, receives).
DecodeResult decode_request(const CanFrame& frame, const ModelSpec& spec) noexcept;
// Decodes a motor→host frame (what the daemon receives).
DecodeResult decode_reply(const CanFrame& frame, const ModelSpec& spec) noexcept;

enum class Direction : std::uint8_t { to_motor, to_host };

// For a passive observer of the bus (candump): which way a frame went. Types
// 17 and 24 look alike in both directions; the byte that holds a known host
// id decides, then the payload.
Direction guess_direction(const CanFrame& frame, std::span<const std::uint8_t> host_ids) noexcept;

// The motor a frame is to or from: bits 7..0 for requests, 15..8 for replies.
std::uint8_t motor_id_of(const CanFrame& frame, Direction direction) noexcept;

// The host ids of the usual tools: vendor 0xFD, Python SDK 0xFF, 0xFE, ROS sample 0x00, 0xAA.
inline constexpr std::array<std::uint8_t, 5> kCommonHostIds{0xFD, 0xFF, 0xFE, 0x00, 0xAA};

}  // namespace robstride::protocol
