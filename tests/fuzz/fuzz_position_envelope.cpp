// SPDX-License-Identifier: Apache-2.0
// The position envelope against an adversary: two clients, interleaved in any order, each sending
// at its own rate setpoints whose every field lies inside the configured limits (so nothing is
// clamped: the push is all torque and momentum), to a motor whose rate, limits and hold gains come
// from the input. The promise (docs/safety.md, "The overshoot bound"): the joint never passes a
// limit by more than two clock periods at the model's top speed plus 0.1 rad, and once the
// clients stop an MIT joint is back within the margin of the range in two seconds. MIT and velocity mode:
// current mode can only cut its outward current, and coasts (docs/safety.md says so).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "envelope_check.hpp"
#include "fuzz_input.hpp"
#include "sim_rig.hpp"

namespace rp = robstride::protocol;
namespace core = robstride::core;

namespace {

using fuzz::Input;
using fuzz::require;

core::Setpoint adversary(Input& in, const core::MotorLimits& l, core::ControlMode mode) {
  core::Setpoint s;
  s.mode = mode;
  s.position = in.in(l.position_min, l.position_max);
  s.velocity = in.in(-l.velocity, l.velocity);
  s.kp = in.in(0, l.kp) * static_cast<float>(in.byte() < 64);  // mostly kp 0: nothing pulls back
  s.kd = in.in(0, l.kd) * static_cast<float>(in.byte() < 128);
  s.torque = in.in(-l.torque, l.torque);
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 12) {
    return 0;
  }
  Input in(data, size);
  static constexpr double kRates[] = {20, 50, 100, 200, 500, 1000};
  const double rate_hz = kRates[in.byte() % 6];
  auto motor = rig::motor("knee", 1, rp::Model::rs03, rate_hz);
  const rp::Ranges& r = motor.spec.ranges;
  motor.limits.position_max = in.in(0.2F, 3.0F);
  motor.limits.position_min = -in.in(0.2F, 3.0F);
  motor.limits.velocity = in.in(1.0F, r.velocity_max);
  motor.limits.torque = in.in(1.0F, r.torque_max / 2);
  motor.limits.kp = in.in(50.0F, r.kp_max / 10);
  motor.limits.kd = in.in(1.0F, r.kd_max / 10);
  motor.hold = core::default_hold_gains(r);
  motor.hold.kp = std::min(motor.hold.kp, motor.limits.kp);
  motor.hold.kd = std::min(motor.hold.kd, motor.limits.kd);
  motor.command_timeout_ms = static_cast<int>(std::ceil(2000.0 / rate_hz)) + 100;
  motor.on_position_limit = (in.byte() & 1) != 0 ? core::PositionLimitAction::hold : core::PositionLimitAction::damp;
  const auto mode = (in.byte() & 1) != 0 ? core::ControlMode::mit : core::ControlMode::velocity;
  motor.mode = mode;
  rig::Rig rig({motor});
  require(rig.ready());
  static_cast<void>(rig.simple(core::AdminOp::enable, 0));
  const core::MotorLimits& l = motor.limits;
  const double bound = 2.0 / rate_hz * r.velocity_max + 0.1;
  const auto past = [&rig, &l] {
    const double p = rig.bus.motor(1)->position();
    return std::max({0.0, p - l.position_max, l.position_min - p});
  };
  // Two clients: each of its own period (1..64 ms), interleaved in the one mailbox as they fall due.
  const int period_a = 1 + in.byte() % 64;
  const int period_b = 1 + in.byte() % 64;
  core::Setpoint a = adversary(in, l, mode);
  core::Setpoint b = adversary(in, l, mode);
  std::uint64_t sequence = 0;
  for (int ms = 0; ms < 1500 && !in.empty(); ++ms) {
    if (ms % period_a == 0) {
      a = (in.byte() & 3) == 0 ? adversary(in, l, mode) : a;
      a.sequence = ++sequence;
      rig.setpoint(0, a);
    }
    if (ms % period_b == 0) {
      b = (in.byte() & 3) == 0 ? adversary(in, l, mode) : b;
      b.sequence = ++sequence;
      rig.setpoint(0, b);
    }
    rig.run(rig::kMs);
    require(past() <= bound);
  }
  // The clients stop pushing; one keeps sending damping only. Back within the margin in 2 s.
  for (int ms = 0; ms < 2000; ++ms) {
    if (ms % 50 == 0) {
      core::Setpoint damping;
      damping.mode = mode;
      damping.kd = std::min(1.0F, l.kd);
      damping.sequence = ++sequence;
      rig.setpoint(0, damping);
    }
    rig.run(rig::kMs);
    require(past() <= bound);
  }
  // MIT pulls back to the limit with the hold gains; velocity mode stops where it is (spd_ref 0).
  const bool pulled_back = mode == core::ControlMode::mit && core::is_enabled_state(rig.status(0).lifecycle);
  require(!pulled_back || past() <= motor.position_limit_margin);
  return 0;
}
