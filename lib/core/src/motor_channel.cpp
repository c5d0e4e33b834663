// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/motor_channel.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

namespace rp = protocol;

namespace index = rp::param_index;

std::int32_t run_mode_of(ControlMode mode) noexcept {
  switch (mode) {
    case ControlMode::position:
      return run_mode::csp;
    case ControlMode::velocity:
      return run_mode::velocity;
    case ControlMode::current:
      return run_mode::current;
    case ControlMode::mit:
    case ControlMode::damp:
    case ControlMode::hold:
      break;
  }
  return run_mode::operation_control;
}

MotorChannel::MotorChannel(const MotorSettings& settings, std::uint8_t host_id) noexcept
    : settings_(settings), host_id_(host_id) {
  status_.can_id = settings.id;
  status_.mode = settings.mode;
}

void MotorChannel::set_lifecycle(Lifecycle to, Reason reason, std::int64_t now_ns, float value,
                                 float expected) noexcept {
  if (to == status_.lifecycle) {
    return;
  }
  MotorEvent e{status_.lifecycle, to, reason, status_.mode, run_mode::unknown, now_ns};
  e.value = value;
  e.expected = expected;
  e.fault_bits = status_.fault_bits;
  e.fault_word = status_.fault_word;
  e.model = settings_.spec.model;
  events_.push(e);
  status_.lifecycle = to;
  if (to != Lifecycle::enabled && to != Lifecycle::timeout) {
    status_.limit_action = false;
    rewrite_param_ = 0;
  }
  if (to == Lifecycle::offline) {
    position_trusted_ = false;  // it may come back rebooted, elsewhere
  }
}

void MotorChannel::report(Reason reason, std::int64_t now_ns, float value, float expected,
                          std::uint16_t param) noexcept {
  MotorEvent e{status_.lifecycle, status_.lifecycle, reason, status_.mode, run_mode::unknown, now_ns};
  e.value = value;
  e.expected = expected;
  e.param = param;
  events_.push(e);
}

float MotorChannel::inside_limits(float position) const noexcept {
  return std::clamp(position, settings_.limits.position_min, settings_.limits.position_max);
}

FrameEnvelope MotorChannel::envelope() const noexcept {
  FrameEnvelope e;
  e.limits = settings_.limits;
  e.can_timeout_ticks = can_timeout_ticks();
  e.side = status_.limit_side;
  e.approach = approach_side_;
  e.hold_kp = settings_.hold.kp;
  e.hold_kd = settings_.hold.kd;
  // The pull's stiffness ramps up from a tenth of hold.kp since the joint went past (or was enabled
  // there): it grows until it beats a load, and a joint far outside is not thrown back at once.
  const double ramp = static_cast<double>(status_.feedback_ns - pull_since_ns_) / kPullRampNs;
  e.pull_kp = settings_.hold.kp * static_cast<float>(std::clamp(0.1 + 0.9 * ramp, 0.1, 1.0));
  return e;
}

void MotorChannel::count_guarded(GuardOutcome outcome) noexcept {
  status_.guard_clamped += outcome == GuardOutcome::clamped ? 1U : 0U;
  status_.guard_blocked += outcome == GuardOutcome::blocked ? 1U : 0U;
}

double MotorChannel::can_timeout_ticks() const noexcept {
  return std::round(rp::can_timeout_ticks(settings_.motor_can_timeout_ms));
}

EnableRefusal MotorChannel::request_enable() noexcept {
  switch (status_.lifecycle) {
    case Lifecycle::fault:
      return EnableRefusal::fault;
    case Lifecycle::estop:
      return EnableRefusal::estop;
    case Lifecycle::offline:
      return EnableRefusal::offline;
    case Lifecycle::enabling:
    case Lifecycle::enabled:
    case Lifecycle::switching:
      return EnableRefusal::none;
    case Lifecycle::disabled:
    case Lifecycle::timeout:
      break;
  }
  if (!status_.configured) {
    return EnableRefusal::not_configured;
  }
  if (run_mode_of(status_.mode) != status_.run_mode) {
    begin_switch(status_.mode, true, status_.feedback_ns);
  } else {
    begin_enabling();
    set_lifecycle(Lifecycle::enabling, Reason::requested, status_.feedback_ns);
  }
  return EnableRefusal::none;
}

void MotorChannel::request_disable() noexcept {
  switch (status_.lifecycle) {
    case Lifecycle::enabling:
    case Lifecycle::enabled:
    case Lifecycle::timeout:
    case Lifecycle::switching:
      set_lifecycle(Lifecycle::disabled, Reason::requested, status_.feedback_ns);
      break;
    default:
      break;
  }
}

void MotorChannel::request_mode(ControlMode mode) noexcept {
  const bool other_firmware_mode = run_mode_of(mode) != status_.run_mode;
  status_.mode = mode;
  switch (status_.lifecycle) {
    case Lifecycle::enabling:
    case Lifecycle::enabled:
    case Lifecycle::timeout:
      if (other_firmware_mode) {
        begin_switch(mode, true, status_.feedback_ns);
      }
      break;
    case Lifecycle::switching:
      if (run_mode_of(mode) != run_mode_of(switch_mode_)) {
        begin_switch(mode, switch_resume_, status_.feedback_ns);
      }
      break;
    case Lifecycle::disabled:
      if (other_firmware_mode && status_.configured) {
        begin_switch(mode, false, status_.feedback_ns);
      }
      break;
    default:
      break;  // fault, estop, offline: the switch happens at the next enable
  }
}

void MotorChannel::clear_fault() noexcept {
  // The fault stays until the motor's own answer to the clear shows none.
  if (status_.lifecycle == Lifecycle::fault) {
    clear_pending_ = true;
    position_trusted_ = false;  // an implausible-feedback fault starts a new track
    implausible_in_a_row_ = 0;
  }
}

void MotorChannel::set_estop(bool on) noexcept {
  estop_ = on;
  if (on) {
    set_lifecycle(Lifecycle::estop, Reason::estop, status_.feedback_ns);
  } else if (status_.lifecycle == Lifecycle::estop) {
    const bool faulted = status_.fault_bits != 0 || status_.fault_word != 0;
    set_lifecycle(faulted ? Lifecycle::fault : Lifecycle::disabled, Reason::estop_released, status_.feedback_ns);
  }
}

void MotorChannel::begin_switch(ControlMode mode, bool resume, std::int64_t now_ns) noexcept {
  switch_mode_ = mode;
  switch_step_ = SwitchStep::stop;
  switch_attempts_ = 0;
  switch_resume_ = resume;
  set_lifecycle(Lifecycle::switching, Reason::requested, now_ns);
}

void MotorChannel::begin_enabling() noexcept {
  // A setpoint from before the motor was enabled is stale: start soft.
  have_setpoint_ = false;
  prime_step_ = 0;
  written_limit_ = -1;
  written_acceleration_ = -1;
  hold_position_ = inside_limits(status_.position);
  next_audit_ns_ = 0;
  pull_since_ns_ = status_.feedback_ns;  // a joint enabled past a limit is pulled back softly first
}

bool MotorChannel::can_lend_slot() const noexcept {
  if (clear_pending_ || clearing_) {
    return false;
  }
  switch (status_.lifecycle) {
    case Lifecycle::enabled:
    case Lifecycle::timeout:
      return true;
    case Lifecycle::disabled:
    case Lifecycle::fault:
    case Lifecycle::estop:
      // Only once the stop is confirmed: the poll it replaces changes nothing then.
      return status_.motor_mode == rp::MotorMode::reset;
    case Lifecycle::enabling:
    case Lifecycle::switching:
    case Lifecycle::offline:
      break;
  }
  return false;
}

void MotorChannel::lend_slot(std::int64_t now_ns, const Setpoint* fresh, bool answered) noexcept {
  begin_slot(now_ns, fresh);
  awaiting_reply_ = answered;
  owes_command_ = status_.lifecycle == Lifecycle::enabled && (owes_command_ || fresh != nullptr);
}

rp::Message MotorChannel::command(std::int64_t now_ns, const Setpoint* fresh) noexcept {
  begin_slot(now_ns, fresh);
  // Owed until a frame carries it: a slot that goes to a read-back or a parameter write leaves it.
  owes_command_ = status_.lifecycle == Lifecycle::enabled && (owes_command_ || fresh != nullptr);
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
    case Lifecycle::switching:
      return switch_frame(now_ns);
    case Lifecycle::enabling:
      return enabling_frame();
    case Lifecycle::enabled:
    case Lifecycle::timeout:
      break;
  }
  if (status_.limit_action) {
    return limit_action_frame();
  }
  if (rewrite_param_ != 0) {
    const std::uint16_t param = rewrite_param_;
    rewrite_param_ = 0;
    if (param == index::can_timeout) {
      return write(param, static_cast<float>(can_timeout_ticks()));
    }
    return write(param, settings_.limits.torque);  // limit_torque; the mode's own limits are written by streaming
  }
  if (audit_due(now_ns)) {
    return audit_frame(now_ns);
  }
  owes_command_ = false;
  return status_.lifecycle == Lifecycle::enabled ? streaming_frame() : timeout_frame();
}

// The guarded parameters of the current firmware mode, read back in turn.
bool MotorChannel::audit_due(std::int64_t now_ns) const noexcept {
  return status_.configured && !stopped_by_timeout() && now_ns >= next_audit_ns_;
}

rp::Message MotorChannel::audit_frame(std::int64_t now_ns) noexcept {
  std::array<std::uint16_t, 3> list{index::can_timeout, 0, 0};
  std::size_t count = 1;
  if (status_.run_mode == run_mode::csp) {
    list[count++] = index::limit_spd;
    list[count++] = index::limit_torque;
  } else if (status_.run_mode == run_mode::velocity) {
    list[count++] = index::limit_cur;
    list[count++] = index::limit_torque;
  }
  audit_asked_ = audit_doubt_ != 0 ? audit_doubt_ : list[audit_cursor_++ % count];
  next_audit_ns_ = now_ns + kAuditIntervalNs;
  return rp::ParamRead{host_id_, settings_.id, audit_asked_};
}

void MotorChannel::on_audit(std::uint16_t param, double value, std::int64_t now_ns) noexcept {
  double expected = value;
  bool drifted = false;
  switch (param) {
    case index::can_timeout:
      expected = can_timeout_ticks();
      drifted = value != expected;
      break;
    case index::limit_spd:
    case index::limit_cur:
      expected = written_limit_;
      drifted = written_limit_ >= 0 && std::fabs(value - expected) > 1e-4 * std::max(1.0, std::fabs(expected));
      break;
    case index::limit_torque:
      expected = settings_.limits.torque;
      drifted = value > expected * (1 + 1e-5);
      break;
    default:
      break;
  }
  if (!drifted) {
    audit_doubt_ = 0;
    return;
  }
  if (audit_doubt_ != param) {
    audit_doubt_ = param;  // a frame damaged on the wire reads wrong once: ask again in the next slot
    next_audit_ns_ = now_ns;
    return;
  }
  audit_doubt_ = 0;
  ++status_.param_drifts;
  report(Reason::param_drift, now_ns, static_cast<float>(value), static_cast<float>(expected), param);
  if (param == index::limit_spd || param == index::limit_cur) {
    written_limit_ = -1;  // streaming writes it again in the next slot
  } else {
    rewrite_param_ = param;
  }
}

rp::Message MotorChannel::limit_action_frame() const noexcept {
  return stay_frame(limit_target_, settings_.on_position_limit == PositionLimitAction::hold);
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

void MotorChannel::begin_slot(std::int64_t now_ns, const Setpoint* fresh) noexcept {
  if (awaiting_reply_) {
    ++status_.missed_replies;
    const bool silent_long = now_ns - status_.feedback_ns >= kOfflineSilenceNs;
    if (++status_.missed_in_a_row >= kOfflineAfterMissed && silent_long && status_.lifecycle != Lifecycle::offline) {
      status_.configured = false;  // it may come back rebooted, with its RAM parameters lost
      set_lifecycle(Lifecycle::offline, Reason::missed_replies, now_ns);
    }
  }
  awaiting_reply_ = true;
  if (++window_requests_ >= kDuplicateWindow) {
    if (window_replies_ > window_requests_ + kDuplicateSlack) {
      ++status_.duplicate_windows;
      report(Reason::duplicate_id, now_ns, static_cast<float>(window_replies_), static_cast<float>(window_requests_));
    }
    window_requests_ = 0;
    window_replies_ = 0;
  }
  // Limits are applied here, whoever wrote the mailbox: no path reaches the
  // motor unlimited. A non-finite setpoint is dropped and the last one stands.
  if (fresh != nullptr) {
    const LimitResult limited = apply_limits(*fresh, settings_.limits);
    if (limited.outcome == LimitOutcome::rejected) {
      ++status_.rejected_setpoints;
    } else {
      status_.clamped_setpoints += limited.outcome == LimitOutcome::clamped ? 1U : 0U;
      take_setpoint(limited.setpoint, now_ns);
    }
  }
  const std::int64_t timeout_ns = static_cast<std::int64_t>(settings_.command_timeout_ms) * 1'000'000;
  if (status_.lifecycle == Lifecycle::enabled && now_ns - setpoint_ns_ > timeout_ns) {
    ++status_.timeouts;
    hold_position_ = inside_limits(status_.position);
    set_lifecycle(Lifecycle::timeout, Reason::command_timeout, now_ns);
  }
}

void MotorChannel::take_setpoint(const Setpoint& limited, std::int64_t now_ns) noexcept {
  const Setpoint& s = limited;
  const bool latched = status_.lifecycle == Lifecycle::timeout && settings_.latch_timeout;
  const bool other_firmware_mode = run_mode_of(s.mode) != status_.run_mode;
  if (!latched) {
    if (status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout ||
        status_.lifecycle == Lifecycle::enabling) {
      if (other_firmware_mode) {
        begin_switch(s.mode, true, now_ns);
      } else if (status_.lifecycle == Lifecycle::timeout) {  // same firmware mode: resume
        if (settings_.on_timeout == TimeoutAction::disable) {
          begin_enabling();  // the timeout stopped the motor: it needs enabling again
          set_lifecycle(Lifecycle::enabling, Reason::setpoint_resumed, now_ns);
        } else {
          set_lifecycle(Lifecycle::enabled, Reason::setpoint_resumed, now_ns);
        }
      }
    } else if (status_.lifecycle == Lifecycle::switching && run_mode_of(s.mode) != run_mode_of(switch_mode_)) {
      begin_switch(s.mode, switch_resume_, now_ns);
    }
  }
  if (s.mode == ControlMode::hold && (!have_setpoint_ || setpoint_.mode != ControlMode::hold)) {
    hold_position_ = inside_limits(status_.position);
  }
  setpoint_ = s;
  have_setpoint_ = true;
  setpoint_ns_ = now_ns;
  status_.mode = s.mode;
  status_.applied_sequence = s.sequence;
}

rp::Message MotorChannel::switch_frame(std::int64_t now_ns) noexcept {
  const std::int32_t target = run_mode_of(switch_mode_);
  switch (switch_step_) {
    case SwitchStep::stop:
      switch_step_ = SwitchStep::write;
      return stop();
    case SwitchStep::write:
      switch_step_ = SwitchStep::read;
      return write(index::run_mode, static_cast<float>(target));
    case SwitchStep::read:
      switch_step_ = SwitchStep::verify;
      run_mode_read_ = run_mode::unknown;
      return rp::ParamRead{host_id_, settings_.id, index::run_mode};
    case SwitchStep::verify:
      break;
  }
  if (run_mode_read_ == target) {
    status_.run_mode = target;
    status_.mode = switch_mode_;
    ++status_.mode_switches;
    if (switch_resume_) {
      begin_enabling();
      set_lifecycle(Lifecycle::enabling, Reason::mode_switched, now_ns);
      return enabling_frame();
    }
    set_lifecycle(Lifecycle::disabled, Reason::mode_switched, now_ns);
    return stop();
  }
  // Firmware may drop the write while it still thinks it is enabled: stop again, write again.
  if (++switch_attempts_ < kModeSwitchAttempts) {
    switch_step_ = SwitchStep::write;
    return stop();
  }
  status_.run_mode = run_mode_read_;
  events_.push(MotorEvent{status_.lifecycle, Lifecycle::disabled, Reason::mode_switch_failed, status_.mode,
                          run_mode_read_, now_ns});
  status_.lifecycle = Lifecycle::disabled;
  return stop();
}

rp::Message MotorChannel::enabling_frame() noexcept {
  // Before type 3, set the firmware mode's references to "stay where you are",
  // so the motor does not chase a stale loc_ref or spd_ref when it wakes.
  // The motor's own watchdog and the mode's limits are written again on every enable: whatever
  // changed them since (another tool, a reboot) does not survive it.
  const int step = prime_step_++;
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

void MotorChannel::alive(std::int64_t now_ns) noexcept {
  awaiting_reply_ = false;
  status_.missed_in_a_row = 0;
  ++status_.replies;
  status_.feedback_ns = now_ns;
  if (status_.lifecycle == Lifecycle::offline) {
    set_lifecycle(Lifecycle::disabled, Reason::answered_again, now_ns);
  }
}

bool MotorChannel::plausible(const rp::Feedback& fb, std::int64_t now_ns) const noexcept {
  if (!position_trusted_) {
    return std::isfinite(fb.position);
  }
  // The farthest the motor can have moved since the last trusted reply, with two periods of slack for
  // replies that arrive bunched; positions wrap inside ±position_max, so a wrap is no jump.
  const double elapsed_s = static_cast<double>(now_ns - trusted_ns_) * 1e-9 + 2.0 / settings_.rate_hz;
  const double reach = settings_.spec.ranges.velocity_max * elapsed_s + kPositionSlackRad;
  const double span = 2.0 * settings_.spec.ranges.position_max;
  const double jump = std::fabs(static_cast<double>(fb.position) - status_.position);
  return std::min(jump, std::fabs(span - jump)) <= reach;
}

void MotorChannel::note_implausible(const rp::Feedback& fb, std::int64_t now_ns) noexcept {
  ++status_.implausible_replies;
  if (++implausible_in_a_row_ < kImplausibleFault) {
    return;
  }
  // Several in a row: either the motor is not where the daemon thinks or another node speaks for it.
  implausible_in_a_row_ = 0;
  position_trusted_ = false;
  if (status_.lifecycle != Lifecycle::estop && status_.lifecycle != Lifecycle::offline) {
    MotorEvent e{status_.lifecycle, Lifecycle::fault,  Reason::implausible_feedback,
                 status_.mode,      run_mode::unknown, now_ns};
    e.value = fb.position;
    events_.push(e);
    status_.lifecycle = Lifecycle::fault;
    status_.limit_action = false;
  }
}

void MotorChannel::watch_position(std::int64_t now_ns) noexcept {
  const MotorLimits& l = settings_.limits;
  const float p = status_.position;
  const LimitSide was = status_.limit_side;
  // A frame stands until the next clock slot, decided on feedback up to a slot old: look two slots ahead.
  const auto lookahead_s = static_cast<float>(2.0 / clock_rate_hz(settings_));
  const LimitSides sides = limit_sides(p, status_.velocity, lookahead_s, l, settings_.position_limit_approach);
  status_.limit_side = sides.side;
  approach_side_ = sides.approach;
  if (was == LimitSide::inside && sides.side != LimitSide::inside) {
    pull_since_ns_ = now_ns;
  }
  const float margin = settings_.position_limit_margin;
  const bool running = status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout;
  if (!running || stopped_by_timeout()) {
    return;
  }
  if (was == LimitSide::inside && status_.limit_side != LimitSide::inside) {
    // From here on the frame guard removes every push further out; said at most once a second.
    ++status_.position_limit_hits;
    if (now_ns >= next_limit_report_ns_) {
      next_limit_report_ns_ = now_ns + kLimitReportIntervalNs;
      report(Reason::position_limit, now_ns, p, inside_limits(p));
    }
  }
  if (!status_.limit_action && (p > l.position_max + margin || p < l.position_min - margin)) {
    limit_target_ = inside_limits(p);
    report(Reason::position_limit, now_ns, p, limit_target_);
    if (settings_.on_position_limit == PositionLimitAction::disable) {
      set_lifecycle(Lifecycle::disabled, Reason::position_limit, now_ns, p, limit_target_);
    } else {
      status_.limit_action = true;
    }
  } else if (status_.limit_action && p <= l.position_max + margin / 2 && p >= l.position_min - margin / 2) {
    status_.limit_action = false;
    report(Reason::inside_limits, now_ns, p, limit_target_);
  }
}

bool MotorChannel::on_reply(const rp::Message& reply, std::int64_t now_ns) noexcept {
  const auto* feedback = std::get_if<rp::Feedback>(&reply);
  const bool answer =
      (feedback != nullptr && !feedback->active_report) || std::holds_alternative<rp::ParamReadReply>(reply) ||
      std::holds_alternative<rp::DeviceIdReply>(reply) || std::holds_alternative<rp::VersionReply>(reply);
  if (answer) {
    ++window_replies_;
  }
  if (feedback != nullptr && !plausible(*feedback, now_ns)) {
    note_implausible(*feedback, now_ns);
    return false;
  }
  if (const auto* fb = feedback) {
    implausible_in_a_row_ = 0;
    position_trusted_ = true;
    trusted_ns_ = now_ns;
    alive(now_ns);
    status_.motor_mode = fb->mode;
    status_.position = fb->position;
    status_.velocity = fb->velocity;
    status_.torque = fb->torque;
    status_.temperature = fb->temperature;
    if (clearing_) {
      clearing_ = false;
      if (fb->faults == 0 && status_.lifecycle == Lifecycle::fault) {
        status_.fault_bits = 0;
        status_.fault_word = 0;
        set_lifecycle(Lifecycle::disabled, Reason::fault_cleared, now_ns);
        watch_position(now_ns);
        return true;
      }
    }
    if (fb->faults != 0) {
      status_.fault_bits |= fb->faults;
      if (status_.lifecycle != Lifecycle::estop) {
        set_lifecycle(Lifecycle::fault, Reason::fault_reported, now_ns);
      }
    } else if (status_.lifecycle == Lifecycle::enabling && fb->mode == rp::MotorMode::run) {
      set_lifecycle(Lifecycle::enabled, Reason::motor_confirmed, now_ns);
      setpoint_ns_ = now_ns;  // the command watchdog starts now
    } else if ((status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout) &&
               !stopped_by_timeout() && fb->mode == rp::MotorMode::reset) {
      // The motor left run mode by itself (its own canTimeout, a reboot): say so, do not re-enable.
      set_lifecycle(Lifecycle::disabled, Reason::left_run_mode, now_ns);
    }
    watch_position(now_ns);
  } else if (const auto* report = std::get_if<rp::FaultReport>(&reply)) {
    status_.fault_word |= report->faults;
    status_.warning_word = report->warnings;
    if (report->faults != 0 && status_.lifecycle != Lifecycle::estop) {
      set_lifecycle(Lifecycle::fault, Reason::fault_reported, now_ns);
    }
  } else if (const auto* read = std::get_if<rp::ParamReadReply>(&reply)) {
    alive(now_ns);
    if (read->index == index::run_mode && read->ok() && status_.lifecycle == Lifecycle::switching &&
        switch_step_ == SwitchStep::verify) {
      run_mode_read_ = read->value[0];
    }
    if (read->index == audit_asked_ && read->ok()) {
      audit_asked_ = 0;
      if (status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout) {
        on_audit(read->index, rp::unpack_param_value(rp::find_parameter(read->index)->type, read->value), now_ns);
      }
    }
  } else if (std::holds_alternative<rp::DeviceIdReply>(reply) || std::holds_alternative<rp::VersionReply>(reply)) {
    alive(now_ns);
  }
  return true;
}

}  // namespace robstride::core
