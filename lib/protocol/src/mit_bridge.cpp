// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/mit_bridge.hpp"

#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/firmware.hpp"
#include "robstride/protocol/names.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::protocol::mit {

namespace {

namespace index = param_index;

Error no_equivalent(const protocol::Message& message) noexcept {
  return Error{ErrorCode::no_equivalent, comm_type_of(message)};
}

std::optional<RunMode> mit_run_mode(double private_mode) noexcept {
  if (private_mode == run_mode::operation_control) {
    return RunMode::mit;
  }
  if (private_mode == run_mode::csp) {
    return RunMode::position;
  }
  if (private_mode == run_mode::velocity) {
    return RunMode::velocity;
  }
  return std::nullopt;
}

BridgeResult write_to_mit(const protocol::ParamWrite& w, const protocol::Message& message,
                          BridgeState& state) noexcept {
  const ParamInfo* info = find_parameter(w.index);
  if (info == nullptr) {
    return no_equivalent(message);
  }
  const auto value = static_cast<float>(unpack_param_value(info->type, w.value));
  switch (w.index) {
    case index::run_mode:
      if (const auto mode = mit_run_mode(value)) {
        return Message{SetRunMode{w.motor_id, *mode}};
      }
      return no_equivalent(message);
    case index::loc_ref:
      return Message{PositionCommand{w.motor_id, value, state.speed_limit}};
    case index::spd_ref:
      return Message{VelocityCommand{w.motor_id, value, state.current_limit}};
    case index::iq_ref:
      return no_equivalent(message);
    case index::limit_spd:
      state.speed_limit = value;
      break;
    case index::limit_cur:
      state.current_limit = value;
      break;
    default:
      break;
  }
  return Message{ParamWrite{w.motor_id, w.index, w.value}};
}

struct ToMit {
  const protocol::Message& message;
  BridgeState& state;

  BridgeResult operator()(const protocol::GetDeviceId& m) const noexcept { return stop(m.motor_id); }
  BridgeResult operator()(const protocol::Stop& m) const noexcept { return stop(m.motor_id); }
  BridgeResult operator()(const protocol::MitCommand& m) const noexcept {
    return Message{Dynamic{m.motor_id, m.position, m.velocity, m.kp, m.kd, m.torque}};
  }
  BridgeResult operator()(const protocol::Enable& m) const noexcept { return Message{Enable{m.motor_id}}; }
  BridgeResult operator()(const protocol::ClearFault& m) const noexcept {
    state.fault_word_read = false;
    return Message{ClearFault{m.motor_id}};
  }
  BridgeResult operator()(const protocol::SetZero& m) const noexcept { return Message{SetZero{m.motor_id}}; }
  BridgeResult operator()(const protocol::SetCanId& m) const noexcept {
    return Message{SetCanId{m.motor_id, m.new_id}};
  }
  BridgeResult operator()(const protocol::ParamRead& m) const noexcept {
    return Message{ParamRead{m.motor_id, m.index}};
  }
  BridgeResult operator()(const protocol::ParamWrite& m) const noexcept { return write_to_mit(m, message, state); }
  BridgeResult operator()(const protocol::Save& m) const noexcept { return Message{Save{m.motor_id}}; }
  BridgeResult operator()(const protocol::SetActiveReport& m) const noexcept {
    return Message{SetActiveReport{m.motor_id, m.enable}};
  }
  BridgeResult operator()(const protocol::SetProtocol& m) const noexcept {
    return Message{SetProtocol{m.motor_id, m.protocol}};
  }
  template <typename Other>
  BridgeResult operator()(const Other&) const noexcept {
    return no_equivalent(message);  // the version query, baud, and motor→host messages
  }

  [[nodiscard]] BridgeResult stop(std::uint8_t motor) const noexcept {
    if (state.fault_word_wanted) {
      state.fault_word_wanted = false;
      state.fault_word_read = true;
      return Message{ReadFault{motor, 0}};
    }
    return Message{Stop{motor}};
  }
};

struct FromMit {
  BridgeState& state;

  std::optional<protocol::Message> operator()(const Status& m) const noexcept {
    protocol::Feedback fb;
    fb.motor_id = m.motor_id;
    fb.host_id = m.host_id;
    fb.mode = m.has_flags ? m.mode : MotorMode::reset;
    fb.faults = m.has_flags && m.fault ? feedback_fault::mit_fault_flag : 0;
    fb.position = m.position;
    fb.velocity = m.velocity;
    fb.torque = m.torque;
    fb.temperature = m.temperature;
    if (fb.faults == 0) {
      state.fault_word_read = false;
      state.fault_word_wanted = false;
    } else if (!state.fault_word_read && fb.mode == MotorMode::reset) {
      state.fault_word_wanted = true;  // only once it has stopped: the read takes a stop's place
    }
    return fb;
  }
  std::optional<protocol::Message> operator()(const UidReply& m) const noexcept {
    return protocol::DeviceIdReply{m.motor_id, m.uid};
  }
  std::optional<protocol::Message> operator()(const FaultStatus& m) const noexcept {
    return protocol::FaultReport{m.motor_id, m.host_id, m.faults, 0};
  }
  std::optional<protocol::Message> operator()(const ParamReply& m) const noexcept {
    if (m.write_echo) {
      return protocol::ParamWriteEcho{m.motor_id, m.index, m.value};
    }
    return protocol::ParamReadReply{m.motor_id, 0, m.index, 0, m.value};
  }
  template <typename Request>
  std::optional<protocol::Message> operator()(const Request&) const noexcept {
    return std::nullopt;
  }
};

}  // namespace

BridgeResult to_mit(const protocol::Message& message, BridgeState& state) {
  return std::visit(ToMit{message, state}, message);
}

std::optional<protocol::Message> from_mit(const Message& reply, BridgeState& state) {
  return std::visit(FromMit{state}, reply);
}

}  // namespace robstride::protocol::mit
