// SPDX-License-Identifier: Apache-2.0
#include "robstride/client/views.hpp"

#include <fmt/format.h>

namespace robstride::client {

std::string_view mode_name(std::optional<core::ControlMode> mode) noexcept {
  return mode ? core::control_mode_name(*mode) : "?";
}

std::string_view lifecycle_name(std::optional<core::Lifecycle> lifecycle) noexcept {
  return lifecycle ? core::lifecycle_name(*lifecycle) : "?";
}

std::string where(const MotorView& motor) { return fmt::format("{}:{}", motor.bus, motor.id); }

}  // namespace robstride::client
