// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/codec.hpp"

#include <algorithm>
#include <cmath>

#include "bytes.hpp"
#include "robstride/protocol/identifier.hpp"
#include "robstride/protocol/scaling.hpp"

namespace robstride::protocol {

namespace {

constexpr unsigned kBits = kPrivateFieldBits;
constexpr std::array<std::uint8_t, 3> kVersionReplySignature{0x00, 0xC4, 0x56};
constexpr std::array<std::uint8_t, 8> kSavePayload{1, 2, 3, 4, 5, 6, 7, 8};
// Types 23/24/25 carry 01 02 03 04 05 06 F_CMD x; byte 7 is don't-care.
constexpr std::array<std::uint8_t, 6> kCommandPrefix{1, 2, 3, 4, 5, 6};
constexpr std::uint8_t kCommandFillByte = 0x08;
constexpr std::uint8_t kVersionQueryMarker = 0xC4;

template <std::size_t N>
bool starts_with(const CanFrame& frame, const std::array<std::uint8_t, N>& prefix) noexcept {
  return std::equal(prefix.begin(), prefix.end(), frame.data.begin());
}

CanFrame frame_with_id(std::uint32_t id) noexcept {
  CanFrame frame;
  frame.id = id;
  return frame;
}

CanFrame command_pattern_frame(CommType type, std::uint8_t host, std::uint8_t motor, std::uint8_t f_cmd) noexcept {
  CanFrame frame = frame_with_id(request_id(type, 0, host, motor));
  std::copy(kCommandPrefix.begin(), kCommandPrefix.end(), frame.data.begin());
  frame.data[6] = f_cmd;
  frame.data[7] = kCommandFillByte;
  return frame;
}

std::uint16_t scale_symmetric(float x, float max) noexcept { return scale_to_uint(x, -max, max, kBits); }
float unscale_symmetric(std::uint16_t u, float max) noexcept { return scale_from_uint(u, -max, max, kBits); }

struct Encoder {
  const Ranges& ranges;

  EncodeResult operator()(const GetDeviceId& m) const noexcept {
    return frame_with_id(request_id(CommType::get_device_id, 0, m.host_id, m.motor_id));
  }

  EncodeResult operator()(const MitCommand& m) const noexcept {
    if (!all_finite({m.position, m.velocity, m.kp, m.kd, m.torque})) {
      return CodecError{CodecErrorCode::non_finite_input};
    }
    const std::uint16_t torque = scale_symmetric(m.torque, ranges.torque_max);
    CanFrame frame =
        frame_with_id(pack_id(FrameId{static_cast<std::uint8_t>(CommType::mit_command), torque, m.motor_id}));
    put_be16(frame, 0, scale_symmetric(m.position, ranges.position_max));
    put_be16(frame, 2, scale_symmetric(m.velocity, ranges.velocity_max));
    put_be16(frame, 4, scale_to_uint(m.kp, 0.0F, ranges.kp_max, kBits));
    put_be16(frame, 6, scale_to_uint(m.kd, 0.0F, ranges.kd_max, kBits));
    return frame;
  }

  EncodeResult operator()(const Enable& m) const noexcept {
    return frame_with_id(request_id(CommType::enable, 0, m.host_id, m.motor_id));
  }

  EncodeResult operator()(const Stop& m) const noexcept {
    return frame_with_id(request_id(CommType::stop, 0, m.host_id, m.motor_id));
  }

  EncodeResult operator()(const ClearFault& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::stop, 0, m.host_id, m.motor_id));
    frame.data[0] = 1;
    return frame;
  }

  EncodeResult operator()(const VersionQuery& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::stop, 0, m.host_id, m.motor_id));
    frame.data[1] = kVersionQueryMarker;
    return frame;
  }

  EncodeResult operator()(const SetZero& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::set_zero, 0, m.host_id, m.motor_id));
    frame.data[0] = 1;
    return frame;
  }

  EncodeResult operator()(const SetCanId& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::set_can_id, m.new_id, m.host_id, m.motor_id));
    frame.data = m.payload;
    return frame;
  }

  EncodeResult operator()(const ParamRead& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::param_read, 0, m.host_id, m.motor_id));
    put_le16(frame, 0, m.index);
    return frame;
  }

  EncodeResult operator()(const ParamWrite& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::param_write, 0, m.host_id, m.motor_id));
    put_le16(frame, 0, m.index);
    std::copy(m.value.begin(), m.value.end(), frame.data.begin() + 4);
    return frame;
  }

  EncodeResult operator()(const Save& m) const noexcept {
    CanFrame frame = frame_with_id(request_id(CommType::save, 0, m.host_id, m.motor_id));
    frame.data = kSavePayload;
    return frame;
  }

  EncodeResult operator()(const SetBaud& m) const noexcept {
    const auto code = static_cast<std::uint8_t>(m.baud);
    if (code < 1 || code > 4) {
      return CodecError{CodecErrorCode::bad_argument, code};
    }
    if (m.cybergear_type22) {
      CanFrame frame = frame_with_id(request_id(CommType::save, 0, m.host_id, m.motor_id));
      frame.data[0] = code;
      return frame;
    }
    return command_pattern_frame(CommType::set_baud, m.host_id, m.motor_id, code);
  }

  EncodeResult operator()(const SetActiveReport& m) const noexcept {
    return command_pattern_frame(CommType::active_report, m.host_id, m.motor_id, m.enable ? 1 : 0);
  }

  EncodeResult operator()(const SetProtocol& m) const noexcept {
    const auto code = static_cast<std::uint8_t>(m.protocol);
    if (code > 2) {
      return CodecError{CodecErrorCode::bad_argument, code};
    }
    return command_pattern_frame(CommType::set_protocol, m.host_id, m.motor_id, code);
  }

  EncodeResult operator()(const DeviceIdReply& m) const noexcept {
    CanFrame frame = frame_with_id(reply_id(CommType::get_device_id, 0, m.motor_id, kDeviceIdReplyMarker));
    frame.data = m.uid;
    return frame;
  }

  EncodeResult operator()(const Feedback& m) const noexcept {
    if (!all_finite({m.position, m.velocity, m.torque, m.temperature})) {
      return CodecError{CodecErrorCode::non_finite_input};
    }
    const auto mode = static_cast<std::uint8_t>(m.mode);
    if (mode > 2) {
      return CodecError{CodecErrorCode::bad_argument, mode};
    }
    const auto status = static_cast<std::uint8_t>((mode << 6) | (m.faults & feedback_fault_mask));
    const CommType type = m.active_report ? CommType::active_report : CommType::feedback;
    CanFrame frame = frame_with_id(reply_id(type, status, m.motor_id, m.host_id));
    put_be16(frame, 0, scale_symmetric(m.position, ranges.position_max));
    put_be16(frame, 2, scale_symmetric(m.velocity, ranges.velocity_max));
    put_be16(frame, 4, scale_symmetric(m.torque, ranges.torque_max));
    const double tenths = std::clamp(std::round(static_cast<double>(m.temperature) * 10.0), 0.0, 65535.0);
    put_be16(frame, 6, static_cast<std::uint16_t>(tenths));
    return frame;
  }

  EncodeResult operator()(const VersionReply& m) const noexcept {
    CanFrame frame = frame_with_id(reply_id(CommType::feedback, 0, m.motor_id, m.host_id));
    std::copy(kVersionReplySignature.begin(), kVersionReplySignature.end(), frame.data.begin());
    std::copy(m.version.parts.begin(), m.version.parts.end(), frame.data.begin() + 3);
    frame.data[7] = m.trailer;
    return frame;
  }

  EncodeResult operator()(const ParamReadReply& m) const noexcept {
    CanFrame frame = frame_with_id(reply_id(CommType::param_read, m.status, m.motor_id, m.host_id));
    put_le16(frame, 0, m.index);
    std::copy(m.value.begin(), m.value.end(), frame.data.begin() + 4);
    return frame;
  }

  EncodeResult operator()(const FaultReport& m) const noexcept {
    CanFrame frame = frame_with_id(reply_id(CommType::fault_report, 0, m.motor_id, m.host_id));
    put_le32(frame, 0, m.faults);
    put_le32(frame, 4, m.warnings);
    return frame;
  }

  EncodeResult operator()(const ParamWriteEcho&) const noexcept { return CodecError{CodecErrorCode::not_private}; }

  static constexpr std::uint8_t feedback_fault_mask = 0x3F;
};

std::optional<CodecError> check_frame_shape(const CanFrame& frame) noexcept {
  if (!frame.extended) {
    return CodecError{CodecErrorCode::standard_id, frame.id};
  }
  if (frame.id > kMaxExtendedId) {
    return CodecError{CodecErrorCode::id_out_of_range, frame.id};
  }
  if (frame.remote) {
    return CodecError{CodecErrorCode::remote_frame, frame.id};
  }
  if (frame.dlc != 8) {
    return CodecError{CodecErrorCode::wrong_dlc, frame.dlc};
  }
  return std::nullopt;
}

struct CheckedFrame {
  FrameId id;
  CommType type;
};

// What both directions check first: the frame's shape and a documented type.
Result<CheckedFrame, CodecError> check_frame(const CanFrame& frame) noexcept {
  if (const auto shape = check_frame_shape(frame)) {
    return *shape;
  }
  const FrameId id = unpack_id(frame.id);
  const auto type = comm_type_from_int(id.type);
  if (!type) {
    return CodecError{CodecErrorCode::unknown_type, id.type};
  }
  return CheckedFrame{id, *type};
}

DecodeResult bad_payload(CommType type) noexcept {
  return CodecError{CodecErrorCode::bad_payload, static_cast<std::uint32_t>(type)};
}

ParamBytes value_bytes(const CanFrame& frame) noexcept {
  return ParamBytes{frame.data[4], frame.data[5], frame.data[6], frame.data[7]};
}

DecodeResult decode_stop_family(const CanFrame& frame, std::uint8_t host, std::uint8_t motor) noexcept {
  if (frame.data[0] == 0 && frame.data[1] == kVersionQueryMarker) {
    return Message{VersionQuery{host, motor}};
  }
  if (frame.data[0] == 0) {
    return Message{Stop{host, motor}};
  }
  if (frame.data[0] == 1) {
    return Message{ClearFault{host, motor}};
  }
  return bad_payload(CommType::stop);
}

DecodeResult decode_type22(const CanFrame& frame, const ModelSpec& spec, std::uint8_t host,
                           std::uint8_t motor) noexcept {
  if (starts_with(frame, kSavePayload)) {
    return Message{Save{host, motor}};
  }
  const std::uint8_t code = frame.data[0];
  const bool rest_zero = std::all_of(frame.data.begin() + 1, frame.data.end(), [](std::uint8_t b) { return b == 0; });
  if (spec.model == Model::cybergear && code >= 1 && code <= 4 && rest_zero) {
    return Message{SetBaud{host, motor, static_cast<Baud>(code), true}};
  }
  return bad_payload(CommType::save);
}

DecodeResult decode_command_pattern(const CanFrame& frame, CommType type, std::uint8_t host,
                                    std::uint8_t motor) noexcept {
  if (!starts_with(frame, kCommandPrefix)) {
    return bad_payload(type);
  }
  const std::uint8_t code = frame.data[6];
  switch (type) {
    case CommType::set_baud:
      if (code < 1 || code > 4) {
        return bad_payload(type);
      }
      return Message{SetBaud{host, motor, static_cast<Baud>(code), false}};
    case CommType::active_report:
      if (code > 1) {
        return bad_payload(type);
      }
      return Message{SetActiveReport{host, motor, code == 1}};
    case CommType::set_protocol:
      if (code > 2) {
        return bad_payload(type);
      }
      return Message{SetProtocol{host, motor, static_cast<Protocol>(code)}};
    default:
      return bad_payload(type);
  }
}

DecodeResult decode_status_frame(const CanFrame& frame, const FrameId& id, const Ranges& ranges,
                                 bool active_report) noexcept {
  const std::uint8_t motor = id.bits15_8();
  const std::uint8_t host = id.low8;
  if (!active_report && starts_with(frame, kVersionReplySignature)) {
    return Message{VersionReply{
        motor, host, FirmwareVersion{{frame.data[3], frame.data[4], frame.data[5], frame.data[6]}}, frame.data[7]}};
  }
  const std::uint8_t status = id.bits23_16();
  const std::uint8_t mode = status >> 6;
  if (mode > 2) {
    return CodecError{CodecErrorCode::bad_mode_state, mode};
  }
  Feedback feedback;
  feedback.motor_id = motor;
  feedback.host_id = host;
  feedback.mode = static_cast<MotorMode>(mode);
  feedback.faults = status & Encoder::feedback_fault_mask;
  feedback.position = unscale_symmetric(get_be16(frame, 0), ranges.position_max);
  feedback.velocity = unscale_symmetric(get_be16(frame, 2), ranges.velocity_max);
  feedback.torque = unscale_symmetric(get_be16(frame, 4), ranges.torque_max);
  feedback.temperature = static_cast<float>(get_be16(frame, 6)) / 10.0F;
  feedback.active_report = active_report;
  return Message{feedback};
}

}  // namespace

EncodeResult encode(const Message& message, const Ranges& ranges) { return std::visit(Encoder{ranges}, message); }

DecodeResult decode_request(const CanFrame& frame, const ModelSpec& spec) noexcept {
  const auto checked = check_frame(frame);
  if (!checked.ok()) {
    return checked.error();
  }
  const auto [id, type] = checked.value();
  const std::uint8_t host = id.bits15_8();
  const std::uint8_t motor = id.low8;
  const Ranges& ranges = spec.ranges;
  switch (type) {
    case CommType::get_device_id:
      if (motor == kDeviceIdReplyMarker) {
        return CodecError{CodecErrorCode::not_a_request, id.type};
      }
      return Message{GetDeviceId{host, motor}};
    case CommType::mit_command:
      return Message{MitCommand{motor, unscale_symmetric(get_be16(frame, 0), ranges.position_max),
                                unscale_symmetric(get_be16(frame, 2), ranges.velocity_max),
                                scale_from_uint(get_be16(frame, 4), 0.0F, ranges.kp_max, kBits),
                                scale_from_uint(get_be16(frame, 6), 0.0F, ranges.kd_max, kBits),
                                unscale_symmetric(id.data16, ranges.torque_max)}};
    case CommType::enable:
      return Message{Enable{host, motor}};
    case CommType::stop:
      return decode_stop_family(frame, host, motor);
    case CommType::set_zero:
      if (frame.data[0] != 1) {
        return bad_payload(type);
      }
      return Message{SetZero{host, motor}};
    case CommType::set_can_id:
      return Message{SetCanId{host, motor, id.bits23_16(), frame.data}};
    case CommType::param_read:
      return Message{ParamRead{host, motor, get_le16(frame, 0)}};
    case CommType::param_write:
      return Message{ParamWrite{host, motor, get_le16(frame, 0), value_bytes(frame)}};
    case CommType::save:
      return decode_type22(frame, spec, host, motor);
    case CommType::set_baud:
    case CommType::active_report:
    case CommType::set_protocol:
      return decode_command_pattern(frame, type, host, motor);
    case CommType::feedback:
    case CommType::fault_report:
      return CodecError{CodecErrorCode::not_a_request, id.type};
  }
  return CodecError{CodecErrorCode::unknown_type, id.type};
}

DecodeResult decode_reply(const CanFrame& frame, const ModelSpec& spec) noexcept {
  const auto checked = check_frame(frame);
  if (!checked.ok()) {
    return checked.error();
  }
  const auto [id, type] = checked.value();
  const std::uint8_t motor = id.bits15_8();
  const std::uint8_t host = id.low8;
  switch (type) {
    case CommType::get_device_id:
      if (host != kDeviceIdReplyMarker) {
        return CodecError{CodecErrorCode::not_a_reply, id.type};
      }
      return Message{DeviceIdReply{motor, frame.data}};
    case CommType::feedback:
      return decode_status_frame(frame, id, spec.ranges, false);
    case CommType::active_report:
      return decode_status_frame(frame, id, spec.ranges, true);
    case CommType::param_read:
      return Message{ParamReadReply{motor, host, get_le16(frame, 0), id.bits23_16(), value_bytes(frame)}};
    case CommType::fault_report:
      return Message{FaultReport{motor, host, get_le32(frame, 0), get_le32(frame, 4)}};
    default:
      return CodecError{CodecErrorCode::not_a_reply, id.type};
  }
}

Direction guess_direction(const CanFrame& frame, std::span<const std::uint8_t> host_ids) noexcept {
  const FrameId id = unpack_id(frame.id);
  const auto is_host = [host_ids](std::uint8_t value) {
    return std::find(host_ids.begin(), host_ids.end(), value) != host_ids.end();
  };
  switch (id.type) {
    case static_cast<std::uint8_t>(CommType::feedback):
    case static_cast<std::uint8_t>(CommType::fault_report):
      return Direction::to_host;
    case static_cast<std::uint8_t>(CommType::get_device_id):
      return id.low8 == kDeviceIdReplyMarker ? Direction::to_host : Direction::to_motor;
    case static_cast<std::uint8_t>(CommType::param_read):
    case static_cast<std::uint8_t>(CommType::active_report): {
      const bool low_is_host = is_host(id.low8);
      const bool mid_is_host = is_host(id.bits15_8());
      if (low_is_host != mid_is_host) {
        return low_is_host ? Direction::to_host : Direction::to_motor;
      }
      if (id.type == static_cast<std::uint8_t>(CommType::active_report)) {
        return starts_with(frame, kCommandPrefix) ? Direction::to_motor : Direction::to_host;
      }
      const bool has_value =
          std::any_of(frame.data.begin() + 4, frame.data.end(), [](std::uint8_t b) { return b != 0; });
      return (id.bits23_16() != 0 || has_value) ? Direction::to_host : Direction::to_motor;
    }
    default:
      return Direction::to_motor;
  }
}

std::uint8_t motor_id_of(const CanFrame& frame, Direction direction) noexcept {
  const FrameId id = unpack_id(frame.id);
  return direction == Direction::to_motor ? id.low8 : id.bits15_8();
}

}  // namespace robstride::protocol
