// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

#include "bytes.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/scaling.hpp"

namespace robstride::protocol::mit {

namespace {

constexpr unsigned kPositionBits = 16;
constexpr unsigned kFieldBits = 12;
constexpr std::uint16_t kTwelveBits = 0x0FFF;
constexpr std::uint8_t kSpecialFill = 0xFF;
constexpr std::size_t kSpecialPrefixBytes = 6;
constexpr float kTemperatureScale = 10.0F;  // the replies carry °C × 10

// Byte 7 of a special command (FF FF FF FF FF FF byte6 byte7).
enum Ending : std::uint8_t {
  kSetHostId = 0x01,
  kSave = 0xF8,
  kActiveReport = 0xF9,
  kSetCanId = 0xFA,
  kFault = 0xFB,
  kEnableOrMode = 0xFC,
  kStopOrProtocol = 0xFD,
  kZero = 0xFE,
};

constexpr std::uint8_t kMaxRunModeOrProtocol = 2;

template <typename T>
DecodeResult decoded(const T& message) noexcept {
  return Message(message);
}

struct Packing {
  const Ranges& r;

  [[nodiscard]] std::uint16_t symmetric(float x, float max, unsigned bits) const noexcept {
    return scale_to_uint(x, -max, max, bits);
  }
  [[nodiscard]] std::uint16_t positive(float x, float max) const noexcept {
    return scale_to_uint(x, 0.0F, max, kFieldBits);
  }
  [[nodiscard]] static float unsymmetric(std::uint32_t u, float max, unsigned bits) noexcept {
    return scale_from_uint(u, -max, max, bits);
  }
};

CanFrame frame_on(IdKind kind, std::uint8_t motor) noexcept {
  CanFrame frame;
  frame.id = request_id(kind, motor);
  frame.extended = false;
  return frame;
}

CanFrame special(std::uint8_t motor, std::uint8_t byte6, std::uint8_t ending) noexcept {
  CanFrame frame = frame_on(IdKind::special, motor);
  std::fill(frame.data.begin(), frame.data.end(), kSpecialFill);
  frame.data[6] = byte6;
  frame.data[7] = ending;
  return frame;
}

void put_f32(CanFrame& frame, std::size_t offset, float value) noexcept {
  put_le32(frame, offset, std::bit_cast<std::uint32_t>(value));
}

float get_f32(const CanFrame& frame, std::size_t offset) noexcept {
  return std::bit_cast<float>(get_le32(frame, offset));
}

ParamBytes value_bytes(const CanFrame& frame) noexcept {
  return ParamBytes{frame.data[4], frame.data[5], frame.data[6], frame.data[7]};
}

void put_value(CanFrame& frame, const ParamBytes& value) noexcept {
  std::copy(value.begin(), value.end(), frame.data.begin() + 4);
}

struct Encoder {
  Packing p;

  EncodeResult operator()(const Enable& m) const { return special(m.motor_id, kSpecialFill, kEnableOrMode); }
  EncodeResult operator()(const Stop& m) const { return special(m.motor_id, kSpecialFill, kStopOrProtocol); }
  EncodeResult operator()(const SetZero& m) const { return special(m.motor_id, kSpecialFill, kZero); }
  EncodeResult operator()(const ClearFault& m) const { return special(m.motor_id, kSpecialFill, kFault); }
  EncodeResult operator()(const ReadFault& m) const {
    if (m.selector == kSpecialFill) {
      return Error{ErrorCode::bad_argument, m.selector};  // FF clears instead
    }
    return special(m.motor_id, m.selector, kFault);
  }
  EncodeResult operator()(const SetRunMode& m) const {
    const auto mode = static_cast<std::uint8_t>(m.mode);
    if (mode > kMaxRunModeOrProtocol) {
      return Error{ErrorCode::bad_argument, mode};
    }
    return special(m.motor_id, mode, kEnableOrMode);
  }
  EncodeResult operator()(const SetCanId& m) const { return special(m.motor_id, m.new_id, kSetCanId); }
  EncodeResult operator()(const SetProtocol& m) const {
    const auto protocol = static_cast<std::uint8_t>(m.protocol);
    if (protocol > kMaxRunModeOrProtocol) {
      return Error{ErrorCode::bad_argument, protocol};
    }
    return special(m.motor_id, protocol, kStopOrProtocol);
  }
  EncodeResult operator()(const SetHostId& m) const { return special(m.motor_id, m.host_id, kSetHostId); }
  EncodeResult operator()(const Save& m) const { return special(m.motor_id, kSpecialFill, kSave); }
  EncodeResult operator()(const SetActiveReport& m) const {
    return special(m.motor_id, m.enable ? 1 : 0, kActiveReport);
  }

  EncodeResult operator()(const Dynamic& m) const {
    if (!all_finite({m.position, m.velocity, m.kp, m.kd, m.torque})) {
      return Error{ErrorCode::non_finite_input, 0};
    }
    CanFrame f = frame_on(IdKind::special, m.motor_id);
    put_be16(f, 0, p.symmetric(m.position, p.r.position_max, kPositionBits));
    const std::uint16_t v = p.symmetric(m.velocity, p.r.velocity_max, kFieldBits);
    const std::uint16_t kp = p.positive(m.kp, p.r.kp_max);
    const std::uint16_t kd = p.positive(m.kd, p.r.kd_max);
    const std::uint16_t t = p.symmetric(m.torque, p.r.torque_max, kFieldBits);
    f.data[2] = static_cast<std::uint8_t>(v >> 4);
    f.data[3] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8));
    f.data[4] = static_cast<std::uint8_t>(kp & 0xFF);
    f.data[5] = static_cast<std::uint8_t>(kd >> 4);
    f.data[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8));
    f.data[7] = static_cast<std::uint8_t>(t & 0xFF);
    return f;
  }

  EncodeResult operator()(const PositionCommand& m) const {
    if (!all_finite({m.position, m.speed})) {
      return Error{ErrorCode::non_finite_input, 0};
    }
    CanFrame f = frame_on(IdKind::position, m.motor_id);
    put_f32(f, 0, m.position);
    put_f32(f, 4, m.speed);
    return f;
  }

  EncodeResult operator()(const VelocityCommand& m) const {
    if (!all_finite({m.velocity, m.current_limit})) {
      return Error{ErrorCode::non_finite_input, 0};
    }
    CanFrame f = frame_on(IdKind::velocity, m.motor_id);
    put_f32(f, 0, m.velocity);
    put_f32(f, 4, m.current_limit);
    return f;
  }

  EncodeResult operator()(const ParamRead& m) const {
    CanFrame f = frame_on(IdKind::param_read, m.motor_id);
    put_le16(f, 0, m.index);
    return f;
  }

  EncodeResult operator()(const ParamWrite& m) const {
    CanFrame f = frame_on(IdKind::param_write, m.motor_id);
    put_le16(f, 0, m.index);
    put_value(f, m.value);
    return f;
  }

  EncodeResult operator()(const Status& m) const {
    if (!all_finite({m.position, m.velocity, m.torque, m.temperature})) {
      return Error{ErrorCode::non_finite_input, 0};
    }
    CanFrame f = frame_on(IdKind::special, m.host_id);
    f.data[0] = m.motor_id;
    put_be16(f, 1, p.symmetric(m.position, p.r.position_max, kPositionBits));
    const std::uint16_t v = p.symmetric(m.velocity, p.r.velocity_max, kFieldBits);
    const std::uint16_t t = p.symmetric(m.torque, p.r.torque_max, kFieldBits);
    f.data[3] = static_cast<std::uint8_t>(v >> 4);
    f.data[4] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (t >> 8));
    f.data[5] = static_cast<std::uint8_t>(t & 0xFF);
    const float tenths = std::round(m.temperature * kTemperatureScale);
    if (m.has_flags) {
      const auto temperature = static_cast<std::uint16_t>(std::clamp(tenths, 0.0F, static_cast<float>(kTwelveBits)));
      f.data[6] = static_cast<std::uint8_t>((static_cast<unsigned>(m.mode) << 6) | (m.fault ? 0x20U : 0U) |
                                            (m.warning ? 0x10U : 0U) | (temperature >> 8));
      f.data[7] = static_cast<std::uint8_t>(temperature & 0xFF);
    } else {
      put_be16(f, 6, static_cast<std::uint16_t>(std::clamp(tenths, 0.0F, 65535.0F)));
    }
    return f;
  }

  EncodeResult operator()(const UidReply& m) const {
    CanFrame f = frame_on(IdKind::special, m.motor_id);
    f.data = m.uid;
    return f;
  }

  EncodeResult operator()(const FaultStatus& m) const {
    CanFrame f = frame_on(IdKind::special, m.host_id);
    f.data[0] = m.motor_id;
    put_le32(f, 1, m.faults);
    return f;
  }

  EncodeResult operator()(const ParamReply& m) const {
    CanFrame f = frame_on(m.write_echo ? IdKind::param_write : IdKind::param_read, m.motor_id);
    put_le16(f, 0, m.index);
    put_value(f, m.value);
    return f;
  }
};

std::optional<Error> frame_problem(const CanFrame& frame) noexcept {
  if (frame.extended) {
    return Error{ErrorCode::extended_id, frame.id};
  }
  if (frame.remote) {
    return Error{ErrorCode::remote_frame, frame.id};
  }
  if (frame.dlc != 8) {
    return Error{ErrorCode::wrong_dlc, frame.dlc};
  }
  if ((frame.id >> 8) > static_cast<std::uint32_t>(IdKind::param_write)) {
    return Error{ErrorCode::unknown_id_kind, frame.id >> 8};
  }
  return std::nullopt;
}

bool is_special(const CanFrame& frame) noexcept {
  return std::all_of(frame.data.begin(), frame.data.begin() + kSpecialPrefixBytes,
                     [](std::uint8_t b) { return b == kSpecialFill; });
}

DecodeResult decode_special(std::uint8_t motor, std::uint8_t byte6, std::uint8_t ending) noexcept {
  const bool filled = byte6 == kSpecialFill;
  const Error unknown{ErrorCode::unknown_special, static_cast<std::uint32_t>((byte6 << 8) | ending)};
  switch (ending) {
    case kEnableOrMode:
      if (filled) {
        return decoded(Enable{motor});
      }
      return byte6 <= kMaxRunModeOrProtocol ? DecodeResult(SetRunMode{motor, static_cast<RunMode>(byte6)})
                                            : DecodeResult(unknown);
    case kStopOrProtocol:
      if (filled) {
        return decoded(Stop{motor});
      }
      return byte6 <= kMaxRunModeOrProtocol ? DecodeResult(SetProtocol{motor, static_cast<Protocol>(byte6)})
                                            : DecodeResult(unknown);
    case kZero:
      return filled ? DecodeResult(SetZero{motor}) : DecodeResult(unknown);
    case kFault:
      return filled ? DecodeResult(ClearFault{motor}) : DecodeResult(ReadFault{motor, byte6});
    case kSetCanId:
      return decoded(SetCanId{motor, byte6});
    case kSetHostId:
      return decoded(SetHostId{motor, byte6});
    case kSave:
      return filled ? DecodeResult(Save{motor}) : DecodeResult(unknown);
    case kActiveReport:
      return byte6 <= 1 ? DecodeResult(SetActiveReport{motor, byte6 == 1}) : DecodeResult(unknown);
    default:
      return unknown;
  }
}

Dynamic decode_dynamic(const CanFrame& f, const Ranges& r) noexcept {
  Dynamic m;
  m.motor_id = static_cast<std::uint8_t>(f.id & 0xFF);
  m.position = Packing::unsymmetric(get_be16(f, 0), r.position_max, kPositionBits);
  const unsigned v = (static_cast<unsigned>(f.data[2]) << 4) | (f.data[3] >> 4);
  const unsigned kp = ((f.data[3] & 0xFU) << 8) | f.data[4];
  const unsigned kd = (static_cast<unsigned>(f.data[5]) << 4) | (f.data[6] >> 4);
  const unsigned t = ((f.data[6] & 0xFU) << 8) | f.data[7];
  m.velocity = Packing::unsymmetric(v, r.velocity_max, kFieldBits);
  m.kp = scale_from_uint(kp, 0.0F, r.kp_max, kFieldBits);
  m.kd = scale_from_uint(kd, 0.0F, r.kd_max, kFieldBits);
  m.torque = Packing::unsymmetric(t, r.torque_max, kFieldBits);
  return m;
}

DecodeResult decode_status(const CanFrame& f, const Ranges& r, StatusLayout layout) noexcept {
  Status m;
  m.host_id = static_cast<std::uint8_t>(f.id & 0xFF);
  m.motor_id = f.data[0];
  m.position = Packing::unsymmetric(get_be16(f, 1), r.position_max, kPositionBits);
  const unsigned v = (static_cast<unsigned>(f.data[3]) << 4) | (f.data[4] >> 4);
  const unsigned t = ((f.data[4] & 0xFU) << 8) | f.data[5];
  m.velocity = Packing::unsymmetric(v, r.velocity_max, kFieldBits);
  m.torque = Packing::unsymmetric(t, r.torque_max, kFieldBits);
  if (layout == StatusLayout::temperature16) {
    m.has_flags = false;
    m.temperature = static_cast<float>(get_be16(f, 6)) / kTemperatureScale;
    return decoded(m);
  }
  const unsigned mode = f.data[6] >> 6;
  if (mode > static_cast<unsigned>(MotorMode::run)) {
    return Error{ErrorCode::bad_mode_state, mode};
  }
  m.mode = static_cast<MotorMode>(mode);
  m.fault = (f.data[6] & 0x20U) != 0;
  m.warning = (f.data[6] & 0x10U) != 0;
  m.temperature = static_cast<float>(((f.data[6] & 0xFU) << 8) | f.data[7]) / kTemperatureScale;
  return decoded(m);
}

}  // namespace

EncodeResult encode(const Message& message, const Ranges& ranges) {
  return std::visit(Encoder{Packing{ranges}}, message);
}

DecodeResult decode_request(const CanFrame& frame, const Ranges& ranges) noexcept {
  if (const auto problem = frame_problem(frame)) {
    return *problem;
  }
  const auto motor = static_cast<std::uint8_t>(frame.id & 0xFF);
  switch (static_cast<IdKind>(frame.id >> 8)) {
    case IdKind::special:
      if (is_special(frame)) {
        return decode_special(motor, frame.data[6], frame.data[7]);
      }
      return decoded(decode_dynamic(frame, ranges));
    case IdKind::position:
    case IdKind::velocity: {
      const float first = get_f32(frame, 0);
      const float second = get_f32(frame, 4);
      if (!all_finite({first, second})) {
        return Error{ErrorCode::non_finite_input, frame.id};
      }
      return static_cast<IdKind>(frame.id >> 8) == IdKind::position ? decoded(PositionCommand{motor, first, second})
                                                                    : decoded(VelocityCommand{motor, first, second});
    }
    case IdKind::param_read:
      return decoded(ParamRead{motor, get_le16(frame, 0)});
    case IdKind::param_write:
      return decoded(ParamWrite{motor, get_le16(frame, 0), value_bytes(frame)});
  }
  return Error{ErrorCode::unknown_id_kind, frame.id >> 8};
}

std::uint8_t reply_motor_id(const CanFrame& frame, std::span<const std::uint8_t> host_ids) noexcept {
  const auto low = static_cast<std::uint8_t>(frame.id & 0xFF);
  const bool from_host = static_cast<IdKind>(frame.id >> 8) == IdKind::special &&
                         std::find(host_ids.begin(), host_ids.end(), low) != host_ids.end();
  return from_host && frame.dlc > 0 ? frame.data[0] : low;
}

DecodeResult decode_reply(const CanFrame& frame, const Ranges& ranges, std::span<const std::uint8_t> host_ids,
                          StatusLayout layout) noexcept {
  if (const auto problem = frame_problem(frame)) {
    return *problem;
  }
  const auto low = static_cast<std::uint8_t>(frame.id & 0xFF);
  switch (static_cast<IdKind>(frame.id >> 8)) {
    case IdKind::special:
      if (std::find(host_ids.begin(), host_ids.end(), low) == host_ids.end()) {
        return decoded(UidReply{low, frame.data});
      }
      if (frame.data[5] == 0 && frame.data[6] == 0 && frame.data[7] == 0) {
        return decoded(FaultStatus{low, frame.data[0], get_le32(frame, 1)});
      }
      return decode_status(frame, ranges, layout);
    case IdKind::param_read:
    case IdKind::param_write:
      return decoded(ParamReply{low, get_le16(frame, 0), value_bytes(frame),
                                static_cast<IdKind>(frame.id >> 8) == IdKind::param_write});
    case IdKind::position:
    case IdKind::velocity:
      break;
  }
  return Error{ErrorCode::not_a_reply, frame.id};
}

}  // namespace robstride::protocol::mit
