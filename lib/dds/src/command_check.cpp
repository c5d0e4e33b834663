#include "robstride/dds/command_check.hpp"

#include <fmt/format.h>

#include <array>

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

Result<core::Setpoint, std::string> check_setpoint(const msg::MotorSetpoint& wire, const core::MotorLimits& limits,
                                                   std::uint64_t sequence) {
  if (wire.mode > static_cast<std::uint8_t>(M::hold)) {
    return fmt::format("mode {} is not 0..5 (mit, position, velocity, current, damp, hold)", wire.mode);
  }
  const auto mode = static_cast<M>(wire.mode);
  for (const Field& f : kFields) {
    if ((f.modes & bit(mode)) == 0 && wire.*f.member != 0.0F) {
      return fmt::format("{} is not used in {} mode (it was {}); send 0 or the right mode", f.name,
                         core::control_mode_name(mode), wire.*f.member);
    }
  }
  core::Setpoint s;
  s.mode = mode;
  s.position = wire.position;
  s.velocity = wire.velocity;
  s.kp = wire.kp;
  s.kd = wire.kd;
  s.torque = wire.torque;
  s.current = wire.current;
  s.velocity_limit = wire.velocity_limit;
  s.current_limit = wire.current_limit;
  s.acceleration = wire.acceleration;
  s.sequence = sequence;
  const core::LimitResult limited = core::apply_limits(s, limits);
  if (limited.outcome == core::LimitOutcome::rejected) {
    return core::describe_limit_result(s, limited);
  }
  return s;
}

}  // namespace robstride::dds
