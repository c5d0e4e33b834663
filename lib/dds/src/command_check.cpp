// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/command_check.hpp"

#include <fmt/format.h>

#include <array>

#include "robstride/dds/wire.hpp"

namespace robstride::dds {

namespace {

struct Field {
  const char* name;
  float msg::MotorSetpoint::*member;
  // The modes that use it, as a bit per core::ControlMode.
  unsigned modes;
};

constexpr unsigned bit(core::ControlMode m) { return 1U << static_cast<unsigned>(m); }

using M = core::ControlMode;
constexpr std::array<Field, 9> kFields{{
    {"position", &msg::MotorSetpoint::position, bit(M::mit) | bit(M::position)},
    {"velocity", &msg::MotorSetpoint::velocity, bit(M::mit) | bit(M::velocity)},
    {"kp", &msg::MotorSetpoint::kp, bit(M::mit)},
    {"kd", &msg::MotorSetpoint::kd, bit(M::mit) | bit(M::damp)},
    {"torque", &msg::MotorSetpoint::torque, bit(M::mit)},
    {"current", &msg::MotorSetpoint::current, bit(M::current)},
    {"velocity_limit", &msg::MotorSetpoint::velocity_limit, bit(M::position)},
    {"current_limit", &msg::MotorSetpoint::current_limit, bit(M::velocity)},
    {"acceleration", &msg::MotorSetpoint::acceleration, bit(M::velocity)},
}};

}  // namespace

Result<core::Setpoint, std::string> check_setpoint(const msg::MotorSetpoint& sample, std::uint64_t sequence) {
  const auto known = wire::control_mode(sample.mode);
  if (!known) {
    return fmt::format("mode {} is not 0..5 (mit, position, velocity, current, damp, hold)", sample.mode);
  }
  const M mode = *known;
  for (const Field& f : kFields) {
    if ((f.modes & bit(mode)) == 0 && sample.*f.member != 0.0F) {
      return fmt::format("{} is not used in {} mode (it was {}); send 0 or the right mode", f.name,
                         core::control_mode_name(mode), sample.*f.member);
    }
  }
  core::Setpoint s;
  s.mode = mode;
  s.position = sample.position;
  s.velocity = sample.velocity;
  s.kp = sample.kp;
  s.kd = sample.kd;
  s.torque = sample.torque;
  s.current = sample.current;
  s.velocity_limit = sample.velocity_limit;
  s.current_limit = sample.current_limit;
  s.acceleration = sample.acceleration;
  s.sequence = sequence;
  if (const char* field = core::non_finite_field(s)) {
    return fmt::format("{} setpoint rejected: {} is not a finite number", core::control_mode_name(mode), field);
  }
  return s;
}

}  // namespace robstride::dds
