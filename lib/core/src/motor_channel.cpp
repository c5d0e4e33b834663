// SPDX-License-Identifier: Apache-2.0
// MotorChannel's lifecycle: requests, slots and replies. Its frames are in motor_frames.cpp.
#include "robstride/core/motor_channel.hpp"

#include <algorithm>
#include <cmath>

#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

namespace rp = protocol;
namespace index = rp::param_index;
namespace ms = motor_state;

MotorChannel::MotorChannel(const MotorSettings& settings, std::uint8_t host_id) noexcept
    : settings_(settings),
      host_id_(host_id),
      trust_(settings.spec.ranges.velocity_max, settings.spec.ranges.position_max, settings.rate_hz),
      // A frame stands until the next clock slot, decided on feedback up to a slot old: look two slots ahead.
      position_watch_(settings.position_limit_margin, settings.position_limit_approach,
                      static_cast<float>(2.0 / clock_rate_hz(settings))) {
  status_.can_id = settings.id;
  status_.mode = settings.mode;
}

void MotorChannel::enter(const MotorState& to, Reason reason, std::int64_t now_ns, float value, float expected,
                         std::int32_t run_mode_read) noexcept {
  state_ = to;
  status_.limit_action = std::holds_alternative<ms::Holding>(state_);
  const Lifecycle next = lifecycle_of(state_);
  if (next == status_.lifecycle) {
    return;
  }
  MotorEvent e{status_.lifecycle, next, reason, status_.mode, run_mode_read, now_ns};
  e.value = value;
  e.expected = expected;
  e.fault_bits = status_.fault_bits;
  e.fault_word = status_.fault_word;
  e.model = settings_.spec.model;
  events_.push(e);
  status_.lifecycle = next;
  if (!running()) {
    rewrite_param_ = 0;
  }
  if (next == Lifecycle::offline) {
    trust_.forget();  // it may come back rebooted, elsewhere
  }
}

void MotorChannel::enter_fault(Reason reason, std::int64_t now_ns, float value) noexcept {
  if (estopped()) {
    return;
  }
  if (std::holds_alternative<ms::Fault>(state_)) {
    if (reason == Reason::implausible_feedback) {
      report(reason, now_ns, value);
    }
    return;  // a clear asked or under way stays
  }
  enter(ms::Fault{}, reason, now_ns, value);
}

bool MotorChannel::estopped() const noexcept {
  const auto* offline = std::get_if<ms::Offline>(&state_);
  return std::holds_alternative<ms::Estop>(state_) || (offline != nullptr && offline->estopped);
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
  e.approach = position_watch_.approach();
  e.hold_kp = settings_.hold.kp;
  e.hold_kd = settings_.hold.kd;
  // The pull's stiffness ramps up from a tenth of hold.kp since the joint went past (or was enabled
  // there): it grows until it beats a load, and a joint far outside is not thrown back at once.
  const double ramp = static_cast<double>(status_.feedback_ns - position_watch_.past_since_ns()) / kPullRampNs;
  e.pull_kp = settings_.hold.kp * static_cast<float>(std::clamp(0.1 + 0.9 * ramp, 0.1, 1.0));
  return e;
}

void MotorChannel::count_guarded(GuardOutcome outcome) noexcept {
  status_.guard_clamped += outcome == GuardOutcome::clamped ? 1U : 0U;
  status_.guard_blocked += outcome == GuardOutcome::blocked ? 1U : 0U;
}

void MotorChannel::note_sent(const protocol::Message& frame) noexcept {
  const auto sent = [this](float position, float velocity, float current) {
    status_.sent_position = position;
    status_.sent_velocity = velocity;
    status_.sent_current = current;
  };
  constexpr float none = MotorStatus::kNothingSent;
  if (const auto* mit = std::get_if<rp::MitCommand>(&frame)) {
    sent(mit->kp > 0 ? mit->position : none, mit->velocity, none);  // with kp 0 the position acts on nothing
  } else if (const auto* write = std::get_if<rp::ParamWrite>(&frame)) {
    const auto value = static_cast<float>(rp::unpack_param_value(rp::ParamType::f32, write->value));
    if (write->index == rp::param_index::loc_ref) {
      sent(value, none, none);
    } else if (write->index == rp::param_index::spd_ref) {
      sent(none, value, none);
    } else if (write->index == rp::param_index::iq_ref) {
      sent(none, none, value);
    }
  } else if (std::holds_alternative<rp::Stop>(frame) || std::holds_alternative<rp::Enable>(frame)) {
    sent(none, none, none);
  }
}

double MotorChannel::can_timeout_ticks() const noexcept {
  return std::round(rp::can_timeout_ticks(settings_.motor_can_timeout_ms));
}

EnableRefusal MotorChannel::request_enable() noexcept {
  if (estopped()) {
    return EnableRefusal::estop;
  }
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
    enter(ms::Enabling{}, Reason::requested, status_.feedback_ns);
  }
  return EnableRefusal::none;
}

void MotorChannel::request_disable() noexcept {
  if (is_enabled_state(status_.lifecycle)) {
    enter(ms::Disabled{}, Reason::requested, status_.feedback_ns);
  }
}

void MotorChannel::request_mode(ControlMode mode) noexcept {
  const bool other_firmware_mode = run_mode_of(mode) != status_.run_mode;
  status_.mode = mode;
  if (const auto* s = std::get_if<ms::Switching>(&state_)) {
    if (run_mode_of(mode) != run_mode_of(s->mode)) {
      begin_switch(mode, s->resume, status_.feedback_ns);
    }
    return;
  }
  switch (status_.lifecycle) {
    case Lifecycle::enabling:
    case Lifecycle::enabled:
    case Lifecycle::timeout:
      if (other_firmware_mode) {
        begin_switch(mode, true, status_.feedback_ns);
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
  if (auto* fault = std::get_if<ms::Fault>(&state_)) {
    fault->clear_pending = true;
    trust_.forget();  // an implausible-feedback fault starts a new track
  }
}

void MotorChannel::set_estop(bool on) noexcept {
  auto* offline = std::get_if<ms::Offline>(&state_);
  if (on) {
    if (offline != nullptr && offline->estopped) {
      return;  // already latched in its silence: a second press changes nothing the operator can see
    }
    if (!std::holds_alternative<ms::Estop>(state_)) {
      enter(ms::Estop{}, Reason::estop, status_.feedback_ns);
    }
  } else if (offline != nullptr) {
    offline->estopped = false;  // still silent; when it answers it is disabled
  } else if (std::holds_alternative<ms::Estop>(state_)) {
    const bool faulted = status_.fault_bits != 0 || status_.fault_word != 0;
    enter(faulted ? MotorState{ms::Fault{}} : MotorState{ms::Disabled{}}, Reason::estop_released, status_.feedback_ns);
  }
}

void MotorChannel::begin_switch(ControlMode mode, bool resume, std::int64_t now_ns) noexcept {
  ms::Switching s;
  s.mode = mode;
  s.resume = resume;
  enter(s, Reason::requested, now_ns);
}

void MotorChannel::begin_enabling() noexcept {
  // A setpoint from before the motor was enabled is stale: start soft.
  have_setpoint_ = false;
  written_limit_ = -1;
  written_acceleration_ = -1;
  hold_position_ = inside_limits(status_.position);
  audit_.restart();
  position_watch_.restart_pull(status_.feedback_ns);  // a joint enabled past a limit is pulled back softly first
}

bool MotorChannel::can_lend_slot() const noexcept {
  if (const auto* fault = std::get_if<ms::Fault>(&state_);
      fault != nullptr && (fault->clear_pending || fault->clearing)) {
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
  if (estopped()) {
    return stop();  // answered by feedback: an e-stopped motor that went silent is seen coming back
  }
  if (auto* s = std::get_if<ms::Switching>(&state_)) {
    return switch_frame(*s, now_ns);
  }
  if (auto* e = std::get_if<ms::Enabling>(&state_)) {
    return enabling_frame(*e);
  }
  if (const auto* h = std::get_if<ms::Holding>(&state_)) {
    return stay_frame(h->target, settings_.on_position_limit == PositionLimitAction::hold);
  }
  if (auto* fault = std::get_if<ms::Fault>(&state_); fault != nullptr && fault->clear_pending) {
    fault->clear_pending = false;
    fault->clearing = true;
    return rp::ClearFault{host_id_, settings_.id};
  }
  switch (status_.lifecycle) {
    case Lifecycle::offline:
      return rp::GetDeviceId{host_id_, settings_.id};
    case Lifecycle::enabled:
    case Lifecycle::timeout:
      return running_frame(now_ns);
    default:
      break;
  }
  return stop();
}

void MotorChannel::begin_slot(std::int64_t now_ns, const Setpoint* fresh) noexcept {
  if (awaiting_reply_ && !silence_expected_) {
    ++status_.missed_replies;
    const bool silent_long = now_ns - status_.feedback_ns >= kOfflineSilenceNs;
    if (++status_.missed_in_a_row >= kOfflineAfterMissed && silent_long && status_.lifecycle != Lifecycle::offline) {
      status_.configured = false;  // it may come back rebooted, with its RAM parameters lost
      enter(ms::Offline{estopped()}, Reason::missed_replies, now_ns);
    }
  }
  awaiting_reply_ = true;
  if (const auto surplus = duplicate_watch_.on_request()) {
    ++status_.duplicate_windows;
    report(Reason::duplicate_id, now_ns, static_cast<float>(surplus->answers), static_cast<float>(surplus->requests));
  }
  // Limits are applied here, whoever wrote the mailbox: no path reaches the
  // motor unlimited. A non-finite setpoint is dropped and the last one stands.
  if (fresh != nullptr) {
    const LimitResult limited = apply_limits(*fresh, settings_.limits);
    // The MIT protocol has no current mode: such a setpoint could only fail a mode switch.
    const bool no_such_mode = settings_.protocol == rp::Protocol::mit && fresh->mode == ControlMode::current;
    if (limited.outcome == LimitOutcome::rejected || no_such_mode) {
      ++status_.rejected_setpoints;
    } else {
      status_.clamped_setpoints += limited.outcome == LimitOutcome::clamped ? 1U : 0U;
      take_setpoint(limited.setpoint, now_ns);
    }
  }
  const std::int64_t timeout_ns = static_cast<std::int64_t>(settings_.command_timeout_ms) * 1'000'000;
  if (status_.lifecycle == Lifecycle::enabled && now_ns - setpoint_ns_ > timeout_ns) {
    time_out(now_ns);
  }
}

void MotorChannel::time_out(std::int64_t now_ns) noexcept {
  ++status_.timeouts;
  hold_position_ = inside_limits(status_.position);
  if (const auto* h = std::get_if<ms::Holding>(&state_)) {
    enter(ms::Holding{h->target, true}, Reason::command_timeout, now_ns);
  } else {
    enter(ms::Timeout{}, Reason::command_timeout, now_ns);
  }
}

void MotorChannel::resume(std::int64_t now_ns) noexcept {
  if (settings_.on_timeout == TimeoutAction::disable) {
    begin_enabling();  // the timeout stopped the motor: it needs enabling again
    enter(ms::Enabling{}, Reason::setpoint_resumed, now_ns);
  } else if (const auto* h = std::get_if<ms::Holding>(&state_)) {
    enter(ms::Holding{h->target, false}, Reason::setpoint_resumed, now_ns);
  } else {
    enter(ms::Enabled{}, Reason::setpoint_resumed, now_ns);
  }
}

void MotorChannel::take_setpoint(const Setpoint& limited, std::int64_t now_ns) noexcept {
  const Setpoint& s = limited;
  const bool latched = status_.lifecycle == Lifecycle::timeout && settings_.latch_timeout;
  const bool other_firmware_mode = run_mode_of(s.mode) != status_.run_mode;
  if (!latched) {
    if (const auto* switching = std::get_if<ms::Switching>(&state_)) {
      if (run_mode_of(s.mode) != run_mode_of(switching->mode)) {
        begin_switch(s.mode, switching->resume, now_ns);
      }
    } else if (running() || status_.lifecycle == Lifecycle::enabling) {
      if (other_firmware_mode) {
        begin_switch(s.mode, true, now_ns);
      } else if (status_.lifecycle == Lifecycle::timeout) {  // same firmware mode: resume
        resume(now_ns);
      }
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

void MotorChannel::heard_in_other_protocol(rp::Protocol spoken, std::int64_t now_ns) noexcept {
  // Only a motor silent in its own protocol: a frame in the other one while it answers is another node's.
  if (status_.lifecycle == Lifecycle::offline && !status_.answers_other_protocol) {
    status_.answers_other_protocol = true;
    report(Reason::wrong_protocol, now_ns, static_cast<float>(spoken), static_cast<float>(settings_.protocol));
  }
}

void MotorChannel::alive(std::int64_t now_ns) noexcept {
  status_.answers_other_protocol = false;
  awaiting_reply_ = false;
  status_.missed_in_a_row = 0;
  ++status_.replies;
  status_.feedback_ns = now_ns;
  if (const auto* offline = std::get_if<ms::Offline>(&state_)) {
    enter(offline->estopped ? MotorState{ms::Estop{}} : MotorState{ms::Disabled{}}, Reason::answered_again, now_ns);
  }
}

void MotorChannel::watch_position(std::int64_t now_ns) noexcept {
  const float p = status_.position;
  const auto* holding = std::get_if<ms::Holding>(&state_);
  const PositionFinding found = position_watch_.observe(settings_.limits, p, status_.velocity, now_ns,
                                                        running() && !stopped_by_timeout(), holding != nullptr);
  status_.limit_side = position_watch_.side();
  if (found.crossed) {
    // From here on the frame guard removes every push further out; said at most once a second.
    ++status_.position_limit_hits;
    if (found.report) {
      report(Reason::position_limit, now_ns, p, found.limit);
    }
  }
  if (found.act) {
    report(Reason::position_limit, now_ns, p, found.limit);
    if (settings_.on_position_limit == PositionLimitAction::disable) {
      enter(ms::Disabled{}, Reason::position_limit, now_ns, p, found.limit);
    } else {
      enter(ms::Holding{found.limit, status_.lifecycle == Lifecycle::timeout}, Reason::position_limit, now_ns);
    }
  } else if (found.released) {
    const float target = holding->target;
    const bool timed_out = holding->timed_out;
    enter(timed_out ? MotorState{ms::Timeout{}} : MotorState{ms::Enabled{}}, Reason::inside_limits, now_ns);
    report(Reason::inside_limits, now_ns, p, target);
  }
}

void MotorChannel::on_feedback(const rp::Feedback& fb, std::int64_t now_ns) noexcept {
  alive(now_ns);
  status_.motor_mode = fb.mode;
  status_.position = fb.position;
  status_.velocity = fb.velocity;
  status_.torque = fb.torque;
  status_.temperature = fb.temperature;
  if (auto* fault = std::get_if<ms::Fault>(&state_); fault != nullptr && fault->clearing) {
    fault->clearing = false;
    if (fb.faults == 0) {
      status_.fault_bits = 0;
      status_.fault_word = 0;
      enter(ms::Disabled{}, Reason::fault_cleared, now_ns);
      watch_position(now_ns);
      return;
    }
  }
  if (fb.faults != 0) {
    status_.fault_bits |= fb.faults;
    enter_fault(Reason::fault_reported, now_ns);
  } else if (std::holds_alternative<ms::Enabling>(state_) && fb.mode == rp::MotorMode::run) {
    enter(ms::Enabled{}, Reason::motor_confirmed, now_ns);
    setpoint_ns_ = now_ns;  // the command watchdog starts now
  } else if (running() && !stopped_by_timeout() && fb.mode == rp::MotorMode::reset) {
    // The motor left run mode by itself (its own canTimeout, a reboot): say so, do not re-enable.
    enter(ms::Disabled{}, Reason::left_run_mode, now_ns);
  }
  watch_position(now_ns);
}

void MotorChannel::on_param_read(const rp::ParamReadReply& read, std::int64_t now_ns) noexcept {
  alive(now_ns);
  if (!read.ok()) {
    return;
  }
  auto* switching = std::get_if<ms::Switching>(&state_);
  if (read.index == index::run_mode && switching != nullptr && switching->step == ms::Switching::Step::verify) {
    switching->run_mode_read = read.value[0];
  }
  if (!audit_.claim(read.index) || !running()) {
    return;
  }
  const double value = rp::unpack_param_value(rp::find_parameter(read.index)->type, read.value);
  const AuditExpectation expected{can_timeout_ticks(), written_limit_, settings_.limits.torque};
  const auto drift = audit_.judge(read.index, value, expected, now_ns);
  if (!drift) {
    return;
  }
  ++status_.param_drifts;
  report(Reason::param_drift, now_ns, static_cast<float>(drift->value), static_cast<float>(drift->expected),
         drift->param);
  if (drift->param == index::limit_spd || drift->param == index::limit_cur) {
    written_limit_ = -1;  // streaming writes it again in the next slot
  } else {
    rewrite_param_ = drift->param;
  }
}

bool MotorChannel::on_reply(const rp::Message& reply, std::int64_t now_ns) noexcept {
  const auto* feedback = std::get_if<rp::Feedback>(&reply);
  const bool answer =
      (feedback != nullptr && !feedback->active_report) || std::holds_alternative<rp::ParamReadReply>(reply) ||
      std::holds_alternative<rp::DeviceIdReply>(reply) || std::holds_alternative<rp::VersionReply>(reply) ||
      std::holds_alternative<rp::ParamWriteEcho>(reply);
  if (answer) {
    duplicate_watch_.on_answer();
  }
  if (feedback != nullptr) {
    switch (trust_.judge(feedback->position, status_.position, now_ns)) {
      case FeedbackTrust::Verdict::trusted:
        on_feedback(*feedback, now_ns);
        return true;
      case FeedbackTrust::Verdict::fault:
        // Several in a row: either the motor is not where the daemon thinks or another node speaks for it.
        if (status_.lifecycle != Lifecycle::offline) {
          enter_fault(Reason::implausible_feedback, now_ns, feedback->position);
        }
        [[fallthrough]];
      case FeedbackTrust::Verdict::dropped:
        ++status_.implausible_replies;
        return false;
    }
  }
  if (const auto* report = std::get_if<rp::FaultReport>(&reply)) {
    status_.fault_word |= report->faults;
    status_.warning_word = report->warnings;
    if (report->faults != 0) {
      enter_fault(Reason::fault_reported, now_ns);
    }
  } else if (const auto* read = std::get_if<rp::ParamReadReply>(&reply)) {
    on_param_read(*read, now_ns);
  } else if (std::holds_alternative<rp::DeviceIdReply>(reply) || std::holds_alternative<rp::VersionReply>(reply) ||
             std::holds_alternative<rp::ParamWriteEcho>(reply)) {
    alive(now_ns);
  }
  return true;
}

}  // namespace robstride::core
