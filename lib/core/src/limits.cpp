// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/limits.hpp"

#include "robstride/core/settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace robstride::core {

namespace {

// The range a field is clamped into: the motor's configured limit for it.
struct Bounds {
  float low;
  float high;
};

Bounds bounds_of(SetpointField field, const MotorLimits& l) noexcept {
  switch (field) {
    case SetpointField::position:
      return {l.position_min, l.position_max};
    case SetpointField::velocity:
      return {-l.velocity, l.velocity};
    case SetpointField::torque:
      return {-l.torque, l.torque};
    case SetpointField::current:
      return {-l.current, l.current};
    case SetpointField::kp:
      return {0.0F, l.kp};
    case SetpointField::kd:
      return {0.0F, l.kd};
    case SetpointField::velocity_limit:
      return {0.0F, l.velocity};
    case SetpointField::current_limit:
      return {0.0F, l.current};
    case SetpointField::acceleration:
      return {0.0F, std::numeric_limits<float>::max()};
  }
  return {0.0F, 0.0F};
}

}  // namespace

HoldGains default_hold_gains(const protocol::Ranges& ranges) noexcept {
  return HoldGains{ranges.kp_max / 50, ranges.kd_max / 10};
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
  for (const SetpointFieldInfo& field : kSetpointFields) {
    if (!std::isfinite(setpoint.*field.member)) {
      return field.name.data();  // the table's names are literals: NUL-terminated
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
  for (const SetpointFieldInfo& field : kSetpointFields) {
    if (!carries(setpoint.mode, field.value)) {
      continue;
    }
    float& value = result.setpoint.*field.member;
    const Bounds b = bounds_of(field.value, l);
    const float limited = std::clamp(value, b.low, b.high);
    if (limited != value) {
      value = limited;
      result.clamped |= mask(field.value);
    }
  }
  result.outcome = result.clamped == 0 ? LimitOutcome::accepted : LimitOutcome::clamped;
  return result;
}

std::string describe_limit_result(const Setpoint& requested, const LimitResult& result) {
  if (result.outcome == LimitOutcome::rejected) {
    return fmt::format("{} setpoint rejected: {} is not a finite number", control_mode_name(requested.mode),
                       result.rejected_field);
  }
  std::string out;
  for (const SetpointFieldInfo& field : kSetpointFields) {
    const float before = requested.*field.member;
    const float after = result.setpoint.*field.member;
    if (before != after) {
      out += fmt::format("{}{} {} clamped to {}", out.empty() ? "" : ", ", field.name, before, after);
    }
  }
  return out;
}

}  // namespace robstride::core
