// SPDX-License-Identifier: Apache-2.0
#include "robstride/client/views.hpp"

#include <fmt/format.h>

#include <chrono>

namespace robstride::client {

std::string_view mode_name(std::optional<core::ControlMode> mode) noexcept {
  return mode ? core::control_mode_name(*mode) : "?";
}

std::string_view lifecycle_name(std::optional<core::Lifecycle> lifecycle) noexcept {
  return lifecycle ? core::lifecycle_name(*lifecycle) : "?";
}

std::string where(const MotorView& motor) { return fmt::format("{}:{}", motor.bus, motor.id); }

std::int64_t sample_age_ns(std::int64_t wall_ns) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() - wall_ns;
}

}  // namespace robstride::client
