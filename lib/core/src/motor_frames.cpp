// SPDX-License-Identifier: Apache-2.0
// The frames MotorChannel sends in its slots: a running motor's stream, enabling's priming writes,
// the steps of a mode switch, and the holds and stops of the safety actions.
#include "robstride/core/motor_channel.hpp"

#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

namespace rp = protocol;
namespace index = rp::param_index;
namespace ms = motor_state;

rp::Message MotorChannel::running_frame(std::int64_t now_ns) noexcept {
  if (rewrite_param_ != 0) {
    const std::uint16_t param = rewrite_param_;
    rewrite_param_ = 0;
    if (param == index::can_timeout) {
      return write(param, static_cast<float>(can_timeout_ticks()));
    }
    return write(param, settings_.limits.torque);  // limit_torque; the mode's own limits are written by streaming
  }
  if (status_.configured && !stopped_by_timeout() && audit_.due(now_ns)) {
    return rp::ParamRead{host_id_, settings_.id, audit_.next_read(status_.run_mode, now_ns)};
  }
  owes_command_ = false;
  return status_.lifecycle == Lifecycle::enabled ? streaming_frame() : timeout_frame();
}

rp::Message MotorChannel::switch_frame(ms::Switching& s, std::int64_t now_ns) noexcept {
  const std::int32_t target = run_mode_of(s.mode);
  switch (s.step) {
    case ms::Switching::Step::stop:
      s.step = ms::Switching::Step::write;
      return stop();
    case ms::Switching::Step::write:
      s.step = ms::Switching::Step::read;
      return write(index::run_mode, static_cast<float>(target));
    case ms::Switching::Step::read:
      s.step = ms::Switching::Step::verify;
      s.run_mode_read = run_mode::unknown;
      return rp::ParamRead{host_id_, settings_.id, index::run_mode};
    case ms::Switching::Step::verify:
      break;
  }
  const std::int32_t read = s.run_mode_read;
  if (read == target) {
    status_.run_mode = target;
    status_.mode = s.mode;
    ++status_.mode_switches;
    if (s.resume) {
      begin_enabling();
      ms::Enabling enabling;
      const rp::Message first = enabling_frame(enabling);
      enter(enabling, Reason::mode_switched, now_ns);
      return first;
    }
    enter(ms::Disabled{}, Reason::mode_switched, now_ns);
    return stop();
  }
  // Firmware may drop the write while it still thinks it is enabled: stop again, write again.
  if (++s.attempts < kModeSwitchAttempts) {
    s.step = ms::Switching::Step::write;
    return stop();
  }
  status_.run_mode = read;
  enter(ms::Disabled{}, Reason::mode_switch_failed, now_ns, 0, 0, read);
  return stop();
}

rp::Message MotorChannel::enabling_frame(ms::Enabling& e) noexcept {
  // Before type 3, set the firmware mode's references to "stay where you are",
  // so the motor does not chase a stale loc_ref or spd_ref when it wakes.
  // The motor's own watchdog and the mode's limits are written again on every enable: whatever
  // changed them since (another tool, a reboot) does not survive it.
  const int step = e.prime_step++;
  if (step == 0) {
    return write(index::can_timeout, static_cast<float>(can_timeout_ticks()));
  }
  switch (status_.run_mode) {
    case run_mode::csp:
      if (step == 1) {
        written_limit_ = velocity_limit();
        return write(index::limit_spd, written_limit_);
      }
      if (step == 2) {
        return write(index::limit_torque, settings_.limits.torque);
      }
      if (step == 3) {
        return write(index::loc_ref, hold_position_);
      }
      break;
    case run_mode::velocity:
      if (step == 1) {
        written_limit_ = current_limit();
        return write(index::limit_cur, written_limit_);
      }
      if (step == 2) {
        return write(index::limit_torque, settings_.limits.torque);
      }
      if (step == 3) {
        return write(index::spd_ref, 0.0F);
      }
      break;
    case run_mode::current:
      if (step == 1) {
        return write(index::iq_ref, 0.0F);
      }
      break;
    default:
      break;
  }
  return rp::Enable{host_id_, settings_.id};
}

rp::Message MotorChannel::streaming_frame() noexcept {
  switch (status_.run_mode) {
    case run_mode::csp: {
      const float limit = velocity_limit();
      if (limit != written_limit_) {
        written_limit_ = limit;
        return write(index::limit_spd, limit);
      }
      const bool tracking = have_setpoint_ && setpoint_.mode == ControlMode::position;
      return write(index::loc_ref, tracking ? setpoint_.position : hold_position_);
    }
    case run_mode::velocity: {
      const bool tracking = have_setpoint_ && setpoint_.mode == ControlMode::velocity;
      const float limit = current_limit();
      if (limit != written_limit_) {
        written_limit_ = limit;
        return write(index::limit_cur, limit);
      }
      if (tracking && setpoint_.acceleration > 0 && setpoint_.acceleration != written_acceleration_) {
        written_acceleration_ = setpoint_.acceleration;
        return write(index::acc_rad, written_acceleration_);
      }
      return write(index::spd_ref, tracking ? setpoint_.velocity : 0.0F);
    }
    case run_mode::current: {
      const bool tracking = have_setpoint_ && setpoint_.mode == ControlMode::current;
      return write(index::iq_ref, tracking ? setpoint_.current : 0.0F);
    }
    default:
      break;
  }
  if (!have_setpoint_) {
    return damp();  // enabled, no setpoint yet: soft until told otherwise
  }
  switch (setpoint_.mode) {
    case ControlMode::mit:
      return rp::MitCommand{settings_.id, setpoint_.position, setpoint_.velocity,
                            setpoint_.kp, setpoint_.kd,       setpoint_.torque};
    case ControlMode::hold:
      return mit_hold(hold_position_);
    default:
      return damp();
  }
}

rp::Message MotorChannel::timeout_frame() noexcept {
  if (settings_.on_timeout == TimeoutAction::disable) {
    return stop();
  }
  return stay_frame(hold_position_, settings_.on_timeout == TimeoutAction::hold);
}

rp::Message MotorChannel::stay_frame(float position, bool hold) const noexcept {
  // A safety action never switches the firmware mode (that passes through
  // stop): position holds `position`, velocity and current go to zero.
  switch (status_.run_mode) {
    case run_mode::csp:
      return write(index::loc_ref, position);
    case run_mode::velocity:
      return write(index::spd_ref, 0.0F);
    case run_mode::current:
      return write(index::iq_ref, 0.0F);
    default:
      break;
  }
  return hold ? mit_hold(position) : damp();
}

rp::Message MotorChannel::damp() const noexcept {
  const bool own_kd = have_setpoint_ && setpoint_.mode == ControlMode::damp && setpoint_.kd > 0;
  return rp::MitCommand{settings_.id, 0.0F, 0.0F, 0.0F, own_kd ? setpoint_.kd : settings_.damp_kd, 0.0F};
}

rp::Message MotorChannel::mit_hold(float position) const noexcept {
  // The configured hold gains, never a client's last ones: those may be kp 0, which holds nothing.
  // The configuration refuses hold kp 0; settings built without it damp instead.
  if (settings_.hold.kp <= 0) {
    return damp();
  }
  return rp::MitCommand{settings_.id, position, 0.0F, settings_.hold.kp, settings_.hold.kd, 0.0F};
}

rp::Message MotorChannel::write(std::uint16_t param, float value) const noexcept {
  const rp::ParamInfo* info = rp::find_parameter(param);
  const auto bytes = rp::pack_param_value(info->type, value);
  return rp::ParamWrite{host_id_, settings_.id, param, bytes.value_or(rp::ParamBytes{})};
}

float MotorChannel::velocity_limit() const noexcept {
  const bool own = have_setpoint_ && setpoint_.mode == ControlMode::position && setpoint_.velocity_limit > 0;
  return own ? setpoint_.velocity_limit : settings_.limits.velocity;
}

float MotorChannel::current_limit() const noexcept {
  const bool own = have_setpoint_ && setpoint_.mode == ControlMode::velocity && setpoint_.current_limit > 0;
  return own ? setpoint_.current_limit : settings_.limits.current;
}

}  // namespace robstride::core
