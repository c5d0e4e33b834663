#include "robstride/core/motor_channel.hpp"

namespace robstride::core {

namespace rp = protocol;

std::string_view lifecycle_name(Lifecycle lifecycle) noexcept {
  switch (lifecycle) {
    case Lifecycle::disabled:
      return "disabled";
    case Lifecycle::enabling:
      return "enabling";
    case Lifecycle::enabled:
      return "enabled";
    case Lifecycle::fault:
      return "fault";
    case Lifecycle::timeout:
      return "timeout";
    case Lifecycle::offline:
      return "offline";
    case Lifecycle::estop:
      return "estop";
  }
  return "unknown";
}

MotorChannel::MotorChannel(const MotorSettings& settings, std::uint8_t host_id) noexcept
    : settings_(settings), host_id_(host_id) {
  status_.mode = settings.mode;
}

bool MotorChannel::request_enable() noexcept {
  if (!streams_in_operation_control(status_.mode)) {
    return false;
  }
  if (status_.lifecycle == Lifecycle::disabled || status_.lifecycle == Lifecycle::timeout) {
    status_.lifecycle = Lifecycle::enabling;
  }
  return status_.lifecycle == Lifecycle::enabling || status_.lifecycle == Lifecycle::enabled;
}

void MotorChannel::request_disable() noexcept {
  if (status_.lifecycle == Lifecycle::enabling || status_.lifecycle == Lifecycle::enabled ||
      status_.lifecycle == Lifecycle::timeout) {
    status_.lifecycle = Lifecycle::disabled;
  }
}

void MotorChannel::clear_fault() noexcept {
  // The fault stays until the motor's own answer to the clear shows none.
  if (status_.lifecycle == Lifecycle::fault) {
    clear_pending_ = true;
  }
}

void MotorChannel::set_estop(bool on) noexcept {
  estop_ = on;
  if (on) {
    status_.lifecycle = Lifecycle::estop;
  } else if (status_.lifecycle == Lifecycle::estop) {
    status_.lifecycle = status_.fault_bits != 0 || status_.fault_word != 0 ? Lifecycle::fault : Lifecycle::disabled;
  }
}

bool MotorChannel::streams_in_operation_control(ControlMode mode) noexcept {
  return mode == ControlMode::mit || mode == ControlMode::damp || mode == ControlMode::hold;
}

rp::Message MotorChannel::command(std::int64_t now_ns, const Setpoint* fresh) noexcept {
  if (awaiting_reply_) {
    ++status_.missed_replies;
    if (++status_.missed_in_a_row >= kOfflineAfterMissed && status_.lifecycle != Lifecycle::offline) {
      status_.lifecycle = Lifecycle::offline;
    }
  }
  awaiting_reply_ = true;
  // Limits are applied here, whoever wrote the mailbox: no path reaches the
  // motor unlimited. A non-finite setpoint is dropped and the last one stands.
  const LimitResult limited = fresh != nullptr ? apply_limits(*fresh, settings_.limits) : LimitResult{};
  if (fresh != nullptr && limited.outcome == LimitOutcome::rejected) {
    ++status_.rejected_setpoints;
  } else if (fresh != nullptr && streams_in_operation_control(fresh->mode)) {
    status_.clamped_setpoints += limited.outcome == LimitOutcome::clamped ? 1U : 0U;
    setpoint_ = limited.setpoint;
    have_setpoint_ = true;
    setpoint_ns_ = now_ns;
    status_.mode = fresh->mode;
    status_.applied_sequence = fresh->sequence;
    if (fresh->mode == ControlMode::hold) {
      hold_position_ = status_.position;
    }
    if (status_.lifecycle == Lifecycle::timeout && !settings_.latch_timeout) {
      status_.lifecycle = Lifecycle::enabled;
    }
  }
  if (estop_) {
    return stop();
  }
  switch (status_.lifecycle) {
    case Lifecycle::offline:
      return rp::GetDeviceId{host_id_, settings_.id};
    case Lifecycle::disabled:
    case Lifecycle::fault:
    case Lifecycle::estop:
      if (clear_pending_ && status_.lifecycle == Lifecycle::fault) {
        clear_pending_ = false;
        clearing_ = true;
        return rp::ClearFault{host_id_, settings_.id};
      }
      return stop();
    case Lifecycle::enabling:
      return rp::Enable{host_id_, settings_.id};
    case Lifecycle::enabled: {
      const std::int64_t timeout_ns = static_cast<std::int64_t>(settings_.command_timeout_ms) * 1'000'000;
      if (now_ns - setpoint_ns_ <= timeout_ns) {
        return streaming_command();
      }
      status_.lifecycle = Lifecycle::timeout;
      ++status_.timeouts;
      hold_position_ = status_.position;
      [[fallthrough]];
    }
    case Lifecycle::timeout:
      switch (settings_.on_timeout) {
        case TimeoutAction::damp:
          return damp();
        case TimeoutAction::hold:
          return hold(hold_position_);
        case TimeoutAction::disable:
          return stop();
      }
  }
  return stop();
}

rp::Message MotorChannel::streaming_command() const noexcept {
  if (!have_setpoint_) {
    return damp();  // enabled, no setpoint yet: soft until told otherwise
  }
  switch (setpoint_.mode) {
    case ControlMode::mit:
      return rp::MitCommand{settings_.id, setpoint_.position, setpoint_.velocity,
                            setpoint_.kp, setpoint_.kd,       setpoint_.torque};
    case ControlMode::hold:
      return hold(hold_position_);
    default:
      return damp();
  }
}

rp::Message MotorChannel::hold(float position) const noexcept {
  // Holding needs stiffness: the last MIT gains when there were any, else damping only.
  const bool have_gains = have_setpoint_ && setpoint_.mode == ControlMode::mit && setpoint_.kp > 0;
  if (!have_gains) {
    return damp();
  }
  return rp::MitCommand{settings_.id, position, 0.0F, setpoint_.kp, setpoint_.kd, 0.0F};
}

void MotorChannel::on_reply(const rp::Message& reply, std::int64_t now_ns) noexcept {
  if (const auto* fb = std::get_if<rp::Feedback>(&reply)) {
    awaiting_reply_ = false;
    status_.missed_in_a_row = 0;
    ++status_.replies;
    status_.feedback_ns = now_ns;
    status_.motor_mode = fb->mode;
    status_.position = fb->position;
    status_.velocity = fb->velocity;
    status_.torque = fb->torque;
    status_.temperature = fb->temperature;
    if (status_.lifecycle == Lifecycle::offline) {
      status_.lifecycle = Lifecycle::disabled;
    }
    if (clearing_) {
      clearing_ = false;
      if (fb->faults == 0 && status_.lifecycle == Lifecycle::fault) {
        status_.fault_bits = 0;
        status_.fault_word = 0;
        status_.lifecycle = Lifecycle::disabled;
        return;
      }
    }
    if (fb->faults != 0) {
      status_.fault_bits |= fb->faults;
      if (status_.lifecycle != Lifecycle::estop) {
        status_.lifecycle = Lifecycle::fault;
      }
    } else if (status_.lifecycle == Lifecycle::enabling && fb->mode == rp::MotorMode::run) {
      status_.lifecycle = Lifecycle::enabled;
      setpoint_ns_ = now_ns;  // the command watchdog starts now
    } else if ((status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout) &&
               fb->mode == rp::MotorMode::reset) {
      // The motor left run mode by itself (its own canTimeout, a reboot): say so, do not re-enable.
      status_.lifecycle = Lifecycle::disabled;
    }
  } else if (const auto* report = std::get_if<rp::FaultReport>(&reply)) {
    status_.fault_word |= report->faults;
    status_.warning_word = report->warnings;
    if (report->faults != 0 && status_.lifecycle != Lifecycle::estop) {
      status_.lifecycle = Lifecycle::fault;
    }
  } else if (std::holds_alternative<rp::DeviceIdReply>(reply)) {
    awaiting_reply_ = false;
    status_.missed_in_a_row = 0;
    ++status_.replies;
    status_.feedback_ns = now_ns;
    if (status_.lifecycle == Lifecycle::offline) {
      status_.lifecycle = Lifecycle::disabled;
    }
  }
}

}  // namespace robstride::core
