// SPDX-License-Identifier: Apache-2.0
// A simulated motor switched to the MIT protocol (reference §A12): the same firmware and physics,
// other frames. Status replies go to the host id of command 9; the uid replies come from the motor.
#include "robstride/protocol/mit.hpp"

#include "robstride/protocol/codec.hpp"
#include "robstride/sim/motor.hpp"

namespace robstride::sim {

namespace {

namespace rp = protocol;
namespace mit = protocol::mit;
namespace index = rp::param_index;

int run_mode_of(mit::RunMode mode) noexcept {
  switch (mode) {
    case mit::RunMode::position:
      return rp::run_mode::csp;
    case mit::RunMode::velocity:
      return rp::run_mode::velocity;
    case mit::RunMode::mit:
      break;
  }
  return rp::run_mode::operation_control;
}

}  // namespace

void Motor::receive_mit(const rp::CanFrame& frame, std::int64_t now) {
  if (frame.extended || (frame.id & 0xFFU) != id_) {
    return;
  }
  const auto decoded = mit::decode_request(frame, config_.spec.ranges);
  if (!decoded.ok()) {
    return;  // silent, as on the private protocol
  }
  const bool parameter_frame = std::holds_alternative<mit::ParamRead>(decoded.value()) ||
                               std::holds_alternative<mit::ParamWrite>(decoded.value());
  if (deaf_to_parameters_ && parameter_frame) {
    return;
  }
  last_rx_ns_ = now;
  handle_mit(decoded.value(), now);
}

void Motor::set_mit_run_mode(mit::RunMode mode) noexcept {
  if (enabled() && config_.quirks.ignore_run_mode_while_enabled) {
    return;
  }
  const int wanted = run_mode_of(mode);
  if (run_mode() != wanted) {
    params_.set(index::run_mode, wanted);
    speed_integral_ = 0;
    profile_active_ = false;
  }
}

void Motor::handle_mit(const mit::Message& message, std::int64_t now) {
  struct Visitor {
    Motor& m;
    std::int64_t now;
    void operator()(const mit::Enable&) const {
      m.enable();
      m.reply_status(now);
    }
    void operator()(const mit::Stop&) const {
      m.disable();
      m.reply_status(now);
    }
    void operator()(const mit::Dynamic& r) const {
      if (m.run_mode() == rp::run_mode::operation_control) {
        m.mit_ = rp::MitCommand{m.id_, r.position, r.velocity, r.kp, r.kd, r.torque};
      }
      m.reply_status(now);
    }
    void operator()(const mit::SetZero&) const {
      if (m.run_mode() != rp::run_mode::csp) {  // "not in position mode"
        m.zero();
      }
      m.reply_status(now);
    }
    void operator()(const mit::ClearFault&) const {
      m.clear_fault();
      m.reply_status(now);
    }
    void operator()(const mit::ReadFault&) const {
      m.queue_mit(mit::FaultStatus{m.mit_host_, m.id_, m.fault_word_}, now);
    }
    void operator()(const mit::SetRunMode& r) const {
      m.set_mit_run_mode(r.mode);
      m.reply_status(now);
    }
    void operator()(const mit::SetCanId& r) const {
      if (m.config_.quirks.ignore_set_id) {
        return;
      }
      m.id_ = r.new_id;
      m.queue_mit(mit::UidReply{m.id_, m.config_.uid}, now);
    }
    void operator()(const mit::SetProtocol& r) const {
      m.pending_protocol_ = r.protocol;
      m.queue_mit(mit::UidReply{m.id_, m.config_.uid}, now);
    }
    void operator()(const mit::SetHostId& r) const {
      m.mit_host_ = r.host_id;
      m.queue_mit(mit::UidReply{m.id_, m.config_.uid}, now);
    }
    void operator()(const mit::PositionCommand& r) const {
      if (m.run_mode() == rp::run_mode::csp) {
        m.params_.set(index::loc_ref, r.position);
        m.params_.set(index::limit_spd, r.speed);
      }
      m.reply_status(now);
    }
    void operator()(const mit::VelocityCommand& r) const {
      if (m.run_mode() == rp::run_mode::velocity) {
        m.params_.set(index::spd_ref, r.velocity);
        m.params_.set(index::limit_cur, r.current_limit);
      }
      m.reply_status(now);
    }
    void operator()(const mit::Save&) const {
      m.params_.save();
      m.queue_mit(mit::UidReply{m.id_, m.config_.uid}, now);
    }
    void operator()(const mit::SetActiveReport& r) const {
      m.report_on_ = r.enable;
      m.report_single_sent_ = false;
      m.next_report_ns_ = now + m.config_.quirks.reply_latency_ns;
      m.reply_status(now);
    }
    void operator()(const mit::ParamRead& r) const {
      if (!m.params_.has(r.index)) {
        return;  // no documented answer to an unknown index: silence
      }
      rp::ParamBytes value = m.params_.bytes(r.index);
      if (!m.params_.is_stored(r.index)) {
        if (const rp::ParamInfo* info = rp::find_parameter(r.index)) {
          value = rp::pack_param_value(info->type, m.read_value(r.index)).value_or(rp::ParamBytes{});
        }
      }
      m.queue_mit(mit::ParamReply{m.id_, r.index, value, false}, now);
    }
    void operator()(const mit::ParamWrite& r) const {
      m.write_parameter(rp::ParamWrite{m.mit_host_, m.id_, r.index, r.value});
      m.queue_mit(mit::ParamReply{m.id_, r.index, r.value, true}, now);
    }
    // Motor-to-host messages never reach here: decode_request refuses them.
    void operator()(const mit::Status&) const {}
    void operator()(const mit::UidReply&) const {}
    void operator()(const mit::FaultStatus&) const {}
    void operator()(const mit::ParamReply&) const {}
  };
  std::visit(Visitor{*this, now}, message);
}

void Motor::reply_status(std::int64_t now) noexcept {
  mit::Status s;
  s.host_id = mit_host_;
  s.motor_id = id_;
  s.position = static_cast<float>(feedback_angle());
  s.velocity = static_cast<float>(physics_.state().velocity);
  s.torque = static_cast<float>(enabled() ? physics_.state().torque : 0.0);
  s.temperature = static_cast<float>(physics_.state().temperature);
  s.has_flags = config_.mit_status_layout == mit::StatusLayout::flags_and_temperature12;
  s.mode = mode_;
  s.fault = fault_word_ != 0;
  s.warning = physics_.state().temperature > config_.thresholds.warning_temperature;
  queue_mit(s, now);
}

void Motor::queue_mit(const mit::Message& message, std::int64_t now) noexcept {
  const auto frame = mit::encode(message, config_.spec.ranges);
  if (frame.ok()) {
    queue_frame(frame.value(), now);
  }
}

}  // namespace robstride::sim
