// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <limits>

#include "robstride/core/limits.hpp"

using namespace robstride::core;

namespace {

MotorLimits arm_limits() {
  MotorLimits l;
  l.position_min = -1.0F;
  l.position_max = 2.0F;
  l.velocity = 5.0F;
  l.torque = 3.0F;
  l.current = 4.0F;
  l.kp = 50.0F;
  l.kd = 2.0F;
  return l;
}

}  // namespace

TEST_CASE("a setpoint inside the limits passes unchanged") {
  Setpoint s{ControlMode::mit, 0.5F, 1.0F, 10.0F, 1.0F, 0.5F};
  const auto r = apply_limits(s, arm_limits());
  CHECK(r.outcome == LimitOutcome::accepted);
  CHECK(r.clamped == 0);
  CHECK(r.setpoint.position == 0.5F);
}

TEST_CASE("each field the mode uses is clamped and reported") {
  Setpoint s{ControlMode::mit, 3.0F, -9.0F, 80.0F, 1.0F, 7.0F};
  const auto r = apply_limits(s, arm_limits());
  CHECK(r.outcome == LimitOutcome::clamped);
  CHECK(r.setpoint.position == 2.0F);
  CHECK(r.setpoint.velocity == -5.0F);
  CHECK(r.setpoint.kp == 50.0F);
  CHECK(r.setpoint.torque == 3.0F);
  CHECK(r.clamped == mask(SetpointField::position, SetpointField::velocity, SetpointField::kp, SetpointField::torque));
  CHECK(describe_limit_result(s, r) ==
        "position 3 clamped to 2, velocity -9 clamped to -5, kp 80 clamped to 50, "
        "torque 7 clamped to 3");
}

TEST_CASE("position, velocity and current modes clamp their own fields") {
  Setpoint pos;
  pos.mode = ControlMode::position;
  pos.position = -4.0F;
  pos.velocity_limit = 20.0F;
  auto r = apply_limits(pos, arm_limits());
  CHECK(r.setpoint.position == -1.0F);
  CHECK(r.setpoint.velocity_limit == 5.0F);

  Setpoint vel;
  vel.mode = ControlMode::velocity;
  vel.velocity = 6.0F;
  vel.current_limit = -1.0F;
  r = apply_limits(vel, arm_limits());
  CHECK(r.setpoint.velocity == 5.0F);
  CHECK(r.setpoint.current_limit == 0.0F);

  Setpoint cur;
  cur.mode = ControlMode::current;
  cur.current = -10.0F;
  CHECK(apply_limits(cur, arm_limits()).setpoint.current == -4.0F);
}

TEST_CASE("a non-finite field is refused, naming the field") {
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Setpoint s{ControlMode::mit, 0.0F, 0.0F, 0.0F, 0.0F, bad};
    const auto r = apply_limits(s, arm_limits());
    CHECK(r.outcome == LimitOutcome::rejected);
    CHECK(std::string(r.rejected_field) == "torque");
    CHECK_THAT(describe_limit_result(s, r), Catch::Contains("rejected: torque is not a finite number"));
  }
}

TEST_CASE("configured limits must lie inside the model's ranges") {
  const auto ranges = robstride::protocol::manual_ranges(robstride::protocol::Model::rs00);
  CHECK_FALSE(limits_problem(limits_from_ranges(ranges), ranges));
  MotorLimits l = limits_from_ranges(ranges);
  l.torque = 20.0F;
  CHECK_THAT(limits_problem(l, ranges).value_or(""),
             Catch::Contains("torque limit 20 must be from 0 to the model's 14"));
  l = limits_from_ranges(ranges);
  l.position_min = 1.0F;
  l.position_max = -1.0F;
  CHECK_THAT(limits_problem(l, ranges).value_or(""), Catch::Contains("min < max"));
  l = limits_from_ranges(ranges);
  l.kd = std::numeric_limits<float>::quiet_NaN();
  CHECK(limits_problem(l, ranges).has_value());
}
