// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/command_check.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace robstride;

namespace {

// The wire's setpoint fields, in core::kSetpointFields' order.
float& wire_field(dds::msg::MotorSetpoint& sample, core::SetpointField field) {
  switch (field) {
    case core::SetpointField::position:
      return sample.position;
    case core::SetpointField::velocity:
      return sample.velocity;
    case core::SetpointField::torque:
      return sample.torque;
    case core::SetpointField::current:
      return sample.current;
    case core::SetpointField::kp:
      return sample.kp;
    case core::SetpointField::kd:
      return sample.kd;
    case core::SetpointField::velocity_limit:
      return sample.velocity_limit;
    case core::SetpointField::current_limit:
      return sample.current_limit;
    case core::SetpointField::acceleration:
      return sample.acceleration;
  }
  return sample.position;
}

}  // namespace

TEST_CASE("a client's setpoint may set the fields its mode carries, and no other") {
  for (const core::ControlModeInfo& mode : core::kControlModes) {
    for (const core::SetpointFieldInfo& field : core::kSetpointFields) {
      CAPTURE(std::string(mode.name), std::string(field.name));
      dds::msg::MotorSetpoint sample{};
      sample.mode = static_cast<std::uint8_t>(mode.value);
      wire_field(sample, field.value) = 0.25F;
      const auto checked = dds::check_setpoint(sample, 7);
      if (core::carries(mode.value, field.value)) {
        REQUIRE(checked.ok());
        CHECK(checked.value().*field.member == 0.25F);  // taken into its own field, not another
        CHECK(checked.value().mode == mode.value);
        CHECK(checked.value().sequence == 7);
      } else {
        REQUIRE_FALSE(checked.ok());
        CHECK(checked.error() == std::string(field.name) + " is not used in " + std::string(mode.name) +
                                     " mode (it was 0.25); send 0 or the right mode");
      }
    }
  }
}

TEST_CASE("a mode outside the table is refused with the table's names") {
  dds::msg::MotorSetpoint sample{};
  sample.mode = 6;
  const auto checked = dds::check_setpoint(sample, 1);
  REQUIRE_FALSE(checked.ok());
  CHECK(checked.error() == "mode 6 is not 0..5 (mit, position, velocity, current, damp, hold)");
}
