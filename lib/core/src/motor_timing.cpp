// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/settings.hpp"

namespace robstride::core {

std::string_view trigger_name(Trigger trigger) noexcept {
  switch (trigger) {
    case Trigger::clock:
      return "clock";
    case Trigger::setpoint:
      return "setpoint";
  }
  return "unknown";
}

std::string_view schedule_plan_name(SchedulePlan plan) noexcept {
  switch (plan) {
    case SchedulePlan::spread:
      return "spread";
    case SchedulePlan::grouped:
      return "grouped";
  }
  return "unknown";
}

double clock_rate_hz(const MotorSettings& motor) noexcept {
  return motor.trigger == Trigger::setpoint ? motor.min_rate_hz : motor.rate_hz;
}

}  // namespace robstride::core
