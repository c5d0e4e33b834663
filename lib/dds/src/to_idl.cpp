// SPDX-License-Identifier: Apache-2.0
#include "to_idl.hpp"

#include <algorithm>

#include "robstride/clock/clock.hpp"
#include "robstride/dds/cyclone_log.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::dds {

void to_state(const core::BusSettings& bus, const core::BusSnapshot& s, std::uint64_t sequence_number,
              std::vector<msg::MotorState>& motors, msg::BusState& out) {
  motors.assign(s.count, msg::MotorState{});
  std::int64_t newest_feedback = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::MotorStatus& m = s.motors[i];
    msg::MotorState& state = motors[i];
    set_text(state.name, bus.motors[i].name);
    state.id = m.can_id;
    state.mode = wire::to_wire(m.mode);
    state.lifecycle = wire::to_wire(m.lifecycle);
    state.run_mode = static_cast<std::int8_t>(m.run_mode);
    state.configured = m.configured;
    state.fault_bits = m.fault_bits;
    state.fault_word = m.fault_word;
    state.warning_word = m.warning_word;
    state.position = m.position;
    state.velocity = m.velocity;
    state.torque = m.torque;
    state.temperature = m.temperature;
    state.feedback_age_ns = m.feedback_ns == 0 ? -1 : s.time_ns - m.feedback_ns;
    state.applied_sequence = m.applied_sequence;
    state.next_slot_ns = s.next_slot_ns[i];
    set_text(state.model, protocol::model_name(bus.motors[i].spec.model));
    state.clamped_setpoints = m.clamped_setpoints;
    state.sent_position = m.sent_position;
    state.sent_velocity = m.sent_velocity;
    state.sent_current = m.sent_current;
    newest_feedback = std::max(newest_feedback, m.feedback_ns);
  }
  out = msg::BusState{};
  set_text(out.bus, bus.name);
  out.sequence_number = sequence_number;
  out.monotonic_ns = s.time_ns;
  out.wall_ns = wall_clock_ns();
  out.newest_feedback_ns = newest_feedback;
  point_at(out.motors, motors);
}

void to_diagnostics(const core::BusSettings& bus, const core::BusSnapshot& s,
                    std::vector<msg::MotorDiagnostics>& motors, msg::BusDiagnostics& out) {
  motors.assign(s.count, msg::MotorDiagnostics{});
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::MotorStatus& m = s.motors[i];
    msg::MotorDiagnostics& d = motors[i];
    set_text(d.name, bus.motors[i].name);
    d.replies = m.replies;
    d.missed_replies = m.missed_replies;
    d.timeouts = m.timeouts;
    d.clamped_setpoints = m.clamped_setpoints;
    d.rejected_setpoints = m.rejected_setpoints;
    d.mode_switches = m.mode_switches;
    d.feedback_age_ns = m.feedback_ns == 0 ? -1 : s.time_ns - m.feedback_ns;
    d.position_limit_hits = m.position_limit_hits;
    d.implausible_replies = m.implausible_replies;
    d.guard_clamped = m.guard_clamped;
    d.guard_blocked = m.guard_blocked;
    d.param_drifts = m.param_drifts;
    d.duplicate_windows = m.duplicate_windows;
    d.stores = m.stores;
  }
  out = msg::BusDiagnostics{};
  set_text(out.bus, bus.name);
  set_text(out.can_interface, bus.interface);
  out.wall_ns = wall_clock_ns();
  out.bus_load = static_cast<float>(s.stats.bus_load);
  out.period_error_min_ns = s.stats.lateness.min_ns;
  out.period_error_avg_ns = s.stats.lateness.avg_ns;
  out.period_error_p99_ns = s.stats.lateness.p99_ns;
  out.period_error_max_ns = s.stats.lateness.max_ns;
  out.overruns = s.stats.overruns;
  out.frames_sent = s.stats.frames_sent;
  out.frames_received = s.stats.frames_received;
  out.frames_dropped = s.stats.send_queue_full;
  out.send_failed = s.stats.send_failed;
  out.error_frames = s.stats.error_frames;
  out.decode_errors = s.stats.decode_errors;
  out.untrusted_frames = s.stats.untrusted_frames;
  out.foreign_frames = s.stats.foreign_frames;
  out.dropped_samples = dropped_samples();
  set_text(out.bus_state, can::bus_state_name(s.stats.bus_state));
  point_at(out.motors, motors);
}

EventKind event_kind(const core::MotorEvent& e) {
  switch (e.reason) {
    case core::Reason::mode_switched:
    case core::Reason::mode_switch_failed:
      return EventKind::mode_switch;
    case core::Reason::position_limit:
    case core::Reason::inside_limits:
      return EventKind::position_limit;
    case core::Reason::implausible_feedback:
      return EventKind::implausible_feedback;
    case core::Reason::param_drift:
      return EventKind::param_drift;
    case core::Reason::duplicate_id:
      return EventKind::duplicate_id;
    case core::Reason::wrong_protocol:
      return EventKind::wrong_protocol;
    default:
      break;
  }
  if (e.from == core::Lifecycle::offline) {
    return EventKind::online;
  }
  switch (e.to) {
    case core::Lifecycle::fault:
      return EventKind::fault;
    case core::Lifecycle::timeout:
      return EventKind::timeout;
    case core::Lifecycle::offline:
      return EventKind::offline;
    case core::Lifecycle::estop:
      return EventKind::estop;
    case core::Lifecycle::enabled:
      return EventKind::enabled;
    case core::Lifecycle::disabled:
      return EventKind::disabled;
    default:
      break;
  }
  return EventKind::state;
}

}  // namespace robstride::dds
