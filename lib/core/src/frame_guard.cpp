// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/frame_guard.hpp"

#include <algorithm>
#include <cmath>

#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

namespace {

namespace rp = protocol;
namespace index = rp::param_index;

// Clamps `value` into [lo, hi], then removes what pushes further beyond the limit the joint is past.
float limit_value(float value, float lo, float hi, LimitSide side, bool& changed) noexcept {
  float limited = std::clamp(value, lo, hi);
  if (side == LimitSide::above) {
    limited = std::min(limited, 0.0F);
  } else if (side == LimitSide::below) {
    limited = std::max(limited, 0.0F);
  }
  changed = changed || limited != value;
  return limited;
}

float clamp_value(float value, float lo, float hi, bool& changed) noexcept {
  return limit_value(value, lo, hi, LimitSide::inside, changed);
}

GuardedFrame guard_mit(rp::MitCommand m, const FrameEnvelope& e) noexcept {
  const bool finite = std::isfinite(m.position) && std::isfinite(m.velocity) && std::isfinite(m.kp) &&
                      std::isfinite(m.kd) && std::isfinite(m.torque);
  if (!finite) {
    return {rp::MitCommand{m.motor_id, 0, 0, 0, 0, 0}, GuardOutcome::blocked};  // no torque at all
  }
  const MotorLimits& l = e.limits;
  bool changed = false;
  m.position = clamp_value(m.position, l.position_min, l.position_max, changed);
  m.velocity = limit_value(m.velocity, -l.velocity, l.velocity, e.approach, changed);
  m.kp = clamp_value(m.kp, 0.0F, l.kp, changed);
  m.kd = clamp_value(m.kd, 0.0F, l.kd, changed);
  m.torque = limit_value(m.torque, -l.torque, l.torque, e.approach, changed);
  if (e.approach != LimitSide::inside && m.kd < std::min(e.hold_kd, l.kd)) {
    m.kd = std::min(e.hold_kd, l.kd);  // brakes what carries the joint on: its own momentum
    changed = true;
  }
  if (e.side != LimitSide::inside && e.hold_kp > 0) {
    // Past a limit the daemon owns the joint: every MIT frame becomes its pull back to the crossed limit.
    const rp::MitCommand pull{m.motor_id, e.side == LimitSide::above ? l.position_max : l.position_min,
                              0,          std::min(e.pull_kp, l.kp),
                              m.kd,       0};
    changed = changed || pull.position != m.position || pull.velocity != m.velocity || pull.kp != m.kp ||
              pull.torque != m.torque;
    m = pull;
  }
  return {m, changed ? GuardOutcome::clamped : GuardOutcome::passed};
}

bool used_run_mode(double value) noexcept {
  return value == rp::run_mode::operation_control || value == rp::run_mode::velocity ||
         value == rp::run_mode::current || value == rp::run_mode::csp;
}

GuardedFrame guard_write(const rp::ParamWrite& w, const FrameEnvelope& e) noexcept {
  const rp::ParamInfo* info = rp::find_parameter(w.index);
  if (info == nullptr) {
    return {rp::ParamRead{w.host_id, w.motor_id, w.index}, GuardOutcome::blocked};
  }
  const double value = rp::unpack_param_value(info->type, w.value);
  const GuardedFrame blocked{rp::ParamRead{w.host_id, w.motor_id, w.index}, GuardOutcome::blocked};
  if (w.index == index::can_timeout) {
    return e.any_can_timeout || value == e.can_timeout_ticks ? GuardedFrame{w, GuardOutcome::passed} : blocked;
  }
  if (w.index == index::run_mode) {
    return used_run_mode(value) ? GuardedFrame{w, GuardOutcome::passed} : blocked;
  }
  if (info->type != rp::ParamType::f32) {
    return {w, GuardOutcome::passed};
  }
  const MotorLimits& l = e.limits;
  const auto f = static_cast<float>(value);
  if (!std::isfinite(f)) {
    return blocked;
  }
  bool changed = false;
  float limited = 0;
  switch (w.index) {
    case index::loc_ref:
      limited = clamp_value(f, l.position_min, l.position_max, changed);
      break;
    case index::spd_ref:
      limited = limit_value(f, -l.velocity, l.velocity, e.approach, changed);
      break;
    case index::iq_ref:
      limited = limit_value(f, -l.current, l.current, e.approach, changed);
      break;
    case index::limit_spd:
    case index::vel_max:
      limited = clamp_value(f, 0.0F, l.velocity, changed);
      break;
    case index::limit_cur:
      limited = clamp_value(f, 0.0F, l.current, changed);
      break;
    case index::limit_torque:
      limited = clamp_value(f, 0.0F, l.torque, changed);
      break;
    default:
      return {w, GuardOutcome::passed};
  }
  if (!changed) {
    return {w, GuardOutcome::passed};
  }
  const auto bytes = rp::pack_param_value(rp::ParamType::f32, limited);
  return {rp::ParamWrite{w.host_id, w.motor_id, w.index, bytes.value_or(rp::ParamBytes{})}, GuardOutcome::clamped};
}

}  // namespace

LimitSides limit_sides(float position, float velocity, float lookahead_s, const MotorLimits& limits,
                       float band) noexcept {
  // A band wider than half the range would make both limits near at once: it is cut to half.
  const float b = std::clamp(band, 0.0F, std::max(0.0F, (limits.position_max - limits.position_min) / 2));
  const auto near = [&limits, b](float p) {
    return p > limits.position_max - b   ? LimitSide::above
           : p < limits.position_min + b ? LimitSide::below
                                         : LimitSide::inside;
  };
  LimitSides sides;
  sides.side = position > limits.position_max   ? LimitSide::above
               : position < limits.position_min ? LimitSide::below
                                                : LimitSide::inside;
  sides.approach = near(position);
  if (sides.approach == LimitSide::inside && std::isfinite(velocity)) {
    sides.approach = near(position + velocity * std::max(0.0F, lookahead_s));
  }
  return sides;
}

GuardedFrame guard_frame(const rp::Message& frame, const FrameEnvelope& envelope) noexcept {
  if (const auto* mit = std::get_if<rp::MitCommand>(&frame)) {
    return guard_mit(*mit, envelope);
  }
  if (const auto* write = std::get_if<rp::ParamWrite>(&frame)) {
    return guard_write(*write, envelope);
  }
  return {frame, GuardOutcome::passed};
}

}  // namespace robstride::core
