// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/settings.hpp"

namespace robstride::core {

double clock_rate_hz(const MotorSettings& motor) noexcept {
  return motor.trigger == Trigger::setpoint ? motor.min_rate_hz : motor.rate_hz;
}

}  // namespace robstride::core
