// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/command_check.hpp"

#include <fmt/format.h>

#include <array>

#include "robstride/dds/wire.hpp"

namespace robstride::dds {

namespace {

// The wire's field for each of core::kSetpointFields, in its order.
constexpr std::array<float msg::MotorSetpoint::*, core::kSetpointFields.size()> kWireFields{
    &msg::MotorSetpoint::position,
    &msg::MotorSetpoint::velocity,
    &msg::MotorSetpoint::kp,
    &msg::MotorSetpoint::kd,
    &msg::MotorSetpoint::torque,
    &msg::MotorSetpoint::current,
    &msg::MotorSetpoint::velocity_limit,
    &msg::MotorSetpoint::current_limit,
    &msg::MotorSetpoint::acceleration,
};

}  // namespace

Result<core::Setpoint, std::string> check_setpoint(const msg::MotorSetpoint& sample, std::uint64_t sequence) {
  const auto known = wire::control_mode(sample.mode);
  if (!known) {
    return fmt::format("mode {} is not 0..{} ({})", sample.mode, core::kControlModes.size() - 1,
                       fmt::join(core::names_in(core::kControlModes), ", "));
  }
  const core::ControlMode mode = *known;
  core::Setpoint s;
  s.mode = mode;
  s.sequence = sequence;
  for (std::size_t i = 0; i < core::kSetpointFields.size(); ++i) {
    const core::SetpointFieldInfo& field = core::kSetpointFields[i];
    const float value = sample.*kWireFields[i];
    if (!core::carries(mode, field.value) && value != 0.0F) {
      return fmt::format("{} is not used in {} mode (it was {}); send 0 or the right mode", field.name,
                         core::control_mode_name(mode), value);
    }
    s.*field.member = value;
  }
  if (const char* field = core::non_finite_field(s)) {
    return fmt::format("{} setpoint rejected: {} is not a finite number", core::control_mode_name(mode), field);
  }
  return s;
}

}  // namespace robstride::dds
