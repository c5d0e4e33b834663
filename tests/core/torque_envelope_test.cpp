// SPDX-License-Identifier: Apache-2.0
// The position envelope against torque, not only against the commanded position: two clients,
// every field of every setpoint inside its configured limit, try to push a joint past its
// position limit and leave it there.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

core::MotorSettings knee(double rate_hz, core::PositionLimitAction action) {
  auto m = rig::motor("knee", 2, protocol::Model::rs03, rate_hz);
  m.limits.position_min = -1.0F;
  m.limits.position_max = 1.0F;
  m.limits.velocity = 8.0F;
  m.limits.torque = 30.0F;
  m.command_timeout_ms = 250;
  m.on_position_limit = action;
  return m;
}

struct Outcome {
  float lowest = 0;  // the sim's position, sampled every millisecond
  float final = 0;
  Lifecycle lifecycle = Lifecycle::disabled;
};

// Client A streams damping at 10 Hz throughout; client B pushes outward for 0.3 s with a setpoint
// the limits leave as it is: pos 0.5, vel -8, kp 0, kd 0, torque -30.
Outcome push_past_the_limit(const core::MotorSettings& motor) {
  rig::Rig rig({motor});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  std::uint64_t sequence = 0;
  Outcome out;
  for (int ms = 0; ms < 3000; ++ms) {
    if (ms % 100 == 0) {
      rig.setpoint(0, rig::mit(0, 0, 1, ++sequence));
    }
    if (ms >= 100 && ms < 400) {
      core::Setpoint push = rig::mit(0.5F, 0, 0, ++sequence);
      push.velocity = -8.0F;
      push.torque = -30.0F;
      rig.setpoint(0, push);
    }
    rig.run(kMs);
    out.lowest = std::min(out.lowest, static_cast<float>(rig.bus.motor(2)->position()));
  }
  out.final = static_cast<float>(rig.bus.motor(2)->position());
  out.lifecycle = rig.status(0).lifecycle;
  return out;
}

}  // namespace

TEST_CASE("a clamped setpoint cannot carry a joint far past its limit, and the hold brings it back") {
  const double rate_hz = GENERATE(20.0, 100.0, 500.0);
  const auto action = GENERATE(core::PositionLimitAction::hold, core::PositionLimitAction::damp);
  CAPTURE(rate_hz, std::string(core::position_limit_action_name(action)));
  const auto motor = knee(rate_hz, action);
  const Outcome out = push_past_the_limit(motor);
  CAPTURE(out.lowest, out.final);
  // docs/safety.md, "Position limits": the overshoot bound, two clock periods at the model's top speed
  // and the hold's braking distance.
  const double bound = 2.0 / rate_hz * motor.spec.ranges.velocity_max + 0.1;
  CAPTURE(bound);
  CHECK(out.lowest >= -1.0 - bound);
  CHECK(out.final >= -1.0F - motor.position_limit_margin / 2);
  CHECK(out.final <= 1.0F);
  CHECK(core::is_enabled_state(out.lifecycle));
}

TEST_CASE("a joint a load carries past its limit is pulled back with the hold gains, disable names the crossing") {
  const auto action = GENERATE(core::PositionLimitAction::hold, core::PositionLimitAction::disable);
  CAPTURE(std::string(core::position_limit_action_name(action)));
  const auto motor = knee(100, action);
  rig::Rig rig({motor});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.motor(2)->set_load_torque(-20); });  // more than hold kp × margin
  std::uint64_t sequence = 0;
  for (int ms = 0; ms < 2000; ++ms) {
    if (ms % 50 == 0) {
      rig.setpoint(0, rig::mit(0, 0, 1, ++sequence));  // damping only: it holds nothing
    }
    rig.run(kMs);
  }
  const float at = static_cast<float>(rig.bus.motor(2)->position());
  CAPTURE(at);
  if (action == core::PositionLimitAction::hold) {
    // The hold at the limit, kp 100 against 20 N·m: 0.2 rad past it, where damping alone let it fall.
    CHECK(at < -1.0F);
    CHECK(at > -1.0F - 20.0F / motor.hold.kp - 0.05F);
    CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
    return;
  }
  CHECK_FALSE(rig.bus.motor(2)->enabled());  // and the load lets it fall: why disable needs a brake
  const auto disabled = std::find_if(rig.events.begin(), rig.events.end(), [](const core::BusMotorEvent& e) {
    return e.event.to == Lifecycle::disabled && e.event.reason == core::Reason::position_limit;
  });
  REQUIRE(disabled != rig.events.end());
  CHECK(disabled->event.value < -1.0F - motor.position_limit_margin);
  CHECK(disabled->event.expected == -1.0F);
  CHECK_THAT(core::describe(disabled->event), Catch::Contains("limit -1.000"));
}

TEST_CASE("a joint enabled far outside its limits is walked back to the limit, not thrown there") {
  auto motor = knee(100, core::PositionLimitAction::hold);
  motor.limits.position_min = 0.8F;  // the sim's joint starts at 0: 0.8 rad below the range
  motor.limits.position_max = 2.0F;
  rig::Rig rig({motor});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  double fastest = 0;
  for (int ms = 0; ms < 3000; ++ms) {
    rig.run(kMs);
    fastest = std::max(fastest, std::fabs(rig.bus.motor(2)->physics().velocity));
  }
  const double at = rig.bus.motor(2)->position();
  CAPTURE(fastest, at);
  // The pull's kp ramps from 10 to 100 over 0.5 s against kd 10: about 2 rad/s at the most, where the
  // full hold kp at once threw it back at 7 rad/s.
  CHECK(fastest < 3.0);
  CHECK(at > 0.8 - motor.position_limit_margin);
  CHECK(at < 0.9);
}
