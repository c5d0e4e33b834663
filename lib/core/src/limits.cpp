// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/limits.hpp"

#include "robstride/core/settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace robstride::core {

namespace {

// Clamps `value` into [lo, hi], recording `bit` when it changed.
void clamp_field(float& value, float lo, float hi, std::uint16_t bit, std::uint16_t& clamped) noexcept {
  const float limited = std::clamp(value, lo, hi);
  if (limited != value) {
    value = limited;
    clamped |= bit;
  }
}

struct FieldRef {
  const char* name;
  float Setpoint::*member;
};

constexpr FieldRef kFields[] = {
    {"position", &Setpoint::position},
    {"velocity", &Setpoint::velocity},
    {"kp", &Setpoint::kp},
    {"kd", &Setpoint::kd},
    {"torque", &Setpoint::torque},
    {"current", &Setpoint::current},
    {"velocity_limit", &Setpoint::velocity_limit},
    {"current_limit", &Setpoint::current_limit},
    {"acceleration", &Setpoint::acceleration},
};

}  // namespace

HoldGains default_hold_gains(const protocol::Ranges& ranges) noexcept {
  return HoldGains{ranges.kp_max / 50, ranges.kd_max / 10};
}

std::string_view timeout_action_name(TimeoutAction action) noexcept {
  switch (action) {
    case TimeoutAction::damp:
      return "damp";
    case TimeoutAction::hold:
      return "hold";
    case TimeoutAction::disable:
      return "disable";
  }
  return "unknown";
}

std::string_view position_limit_action_name(PositionLimitAction action) noexcept {
  switch (action) {
    case PositionLimitAction::hold:
      return "hold";
    case PositionLimitAction::damp:
      return "damp";
    case PositionLimitAction::disable:
      return "disable";
  }
  return "unknown";
}

std::string_view control_mode_name(ControlMode mode) noexcept {
  switch (mode) {
    case ControlMode::mit:
      return "mit";
    case ControlMode::position:
      return "position";
    case ControlMode::velocity:
      return "velocity";
    case ControlMode::current:
      return "current";
    case ControlMode::damp:
      return "damp";
    case ControlMode::hold:
      return "hold";
  }
  return "unknown";
}

std::optional<ControlMode> control_mode_named(std::string_view name) noexcept {
  for (const auto mode : {ControlMode::mit, ControlMode::position, ControlMode::velocity, ControlMode::current,
                          ControlMode::damp, ControlMode::hold}) {
    if (control_mode_name(mode) == name) {
      return mode;
    }
  }
  return std::nullopt;
}

MotorLimits limits_from_ranges(const protocol::Ranges& r) noexcept {
  return MotorLimits{-r.position_max, r.position_max, r.velocity_max, r.torque_max, r.current_max, r.kp_max, r.kd_max};
}

std::optional<std::string> limits_problem(const MotorLimits& l, const protocol::Ranges& r) {
  const auto over = [](float value, float max) { return !(value >= 0.0F) || value > max; };
  if (!(l.position_min < l.position_max)) {
    return fmt::format("position limits [{}, {}] must have min < max", l.position_min, l.position_max);
  }
  if (l.position_min < -r.position_max || l.position_max > r.position_max) {
    return fmt::format("position limits [{}, {}] exceed the model's ±{} rad", l.position_min, l.position_max,
                       r.position_max);
  }
  if (over(l.velocity, r.velocity_max)) {
    return fmt::format("velocity limit {} must be from 0 to the model's {} rad/s", l.velocity, r.velocity_max);
  }
  if (over(l.torque, r.torque_max)) {
    return fmt::format("torque limit {} must be from 0 to the model's {} N·m", l.torque, r.torque_max);
  }
  if (over(l.current, r.current_max)) {
    return fmt::format("current limit {} must be from 0 to the model's {} A", l.current, r.current_max);
  }
  if (over(l.kp, r.kp_max)) {
    return fmt::format("kp limit {} must be from 0 to the model's {}", l.kp, r.kp_max);
  }
  if (over(l.kd, r.kd_max)) {
    return fmt::format("kd limit {} must be from 0 to the model's {}", l.kd, r.kd_max);
  }
  return std::nullopt;
}

const char* non_finite_field(const Setpoint& setpoint) noexcept {
  for (const FieldRef& field : kFields) {
    if (!std::isfinite(setpoint.*field.member)) {
      return field.name;
    }
  }
  return nullptr;
}

LimitResult apply_limits(const Setpoint& setpoint, const MotorLimits& l) noexcept {
  LimitResult result;
  result.setpoint = setpoint;
  if (const char* field = non_finite_field(setpoint)) {
    result.outcome = LimitOutcome::rejected;
    result.rejected_field = field;
    return result;
  }
  Setpoint& s = result.setpoint;
  std::uint16_t& c = result.clamped;
  switch (setpoint.mode) {
    case ControlMode::mit:
      clamp_field(s.position, l.position_min, l.position_max, clamped_field::position, c);
      clamp_field(s.velocity, -l.velocity, l.velocity, clamped_field::velocity, c);
      clamp_field(s.kp, 0.0F, l.kp, clamped_field::kp, c);
      clamp_field(s.kd, 0.0F, l.kd, clamped_field::kd, c);
      clamp_field(s.torque, -l.torque, l.torque, clamped_field::torque, c);
      break;
    case ControlMode::position:
      clamp_field(s.position, l.position_min, l.position_max, clamped_field::position, c);
      clamp_field(s.velocity_limit, 0.0F, l.velocity, clamped_field::velocity_limit, c);
      break;
    case ControlMode::velocity:
      clamp_field(s.velocity, -l.velocity, l.velocity, clamped_field::velocity, c);
      clamp_field(s.current_limit, 0.0F, l.current, clamped_field::current_limit, c);
      clamp_field(s.acceleration, 0.0F, std::numeric_limits<float>::max(), clamped_field::acceleration, c);
      break;
    case ControlMode::current:
      clamp_field(s.current, -l.current, l.current, clamped_field::current, c);
      break;
    case ControlMode::damp:
      clamp_field(s.kd, 0.0F, l.kd, clamped_field::kd, c);
      break;
    case ControlMode::hold:
      break;
  }
  result.outcome = c == 0 ? LimitOutcome::accepted : LimitOutcome::clamped;
  return result;
}

std::string describe_limit_result(const Setpoint& requested, const LimitResult& result) {
  if (result.outcome == LimitOutcome::rejected) {
    return fmt::format("{} setpoint rejected: {} is not a finite number", control_mode_name(requested.mode),
                       result.rejected_field);
  }
  std::string out;
  for (const FieldRef& field : kFields) {
    const float before = requested.*field.member;
    const float after = result.setpoint.*field.member;
    if (before != after) {
      out += fmt::format("{}{} {} clamped to {}", out.empty() ? "" : ", ", field.name, before, after);
    }
  }
  return out;
}

}  // namespace robstride::core
