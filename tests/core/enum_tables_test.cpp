// SPDX-License-Identifier: Apache-2.0
// The enum tables (core/named.hpp) are what the configuration, the CLI, the logs and the DDS
// check read: every name must lead back to its value, and apply_limits must clamp exactly what
// the control-mode table says a mode carries.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "robstride/core/limits.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/core/settings.hpp"

using namespace robstride::core;

namespace {

template <typename Table, typename Name, typename Named>
void check_round_trip(const Table& table, Name name_of, Named named) {
  std::set<std::string> seen;
  for (const auto& entry : table) {
    CAPTURE(std::string(entry.name));
    CHECK(name_of(entry.value) == entry.name);
    CHECK(named(entry.name) == entry.value);
    CHECK(seen.insert(std::string(entry.name)).second);
  }
  CHECK_FALSE(named("no such name").has_value());
}

}  // namespace

TEST_CASE("every enum's names lead back to their values, and no two are alike") {
  check_round_trip(kControlModes, control_mode_name, control_mode_named);
  check_round_trip(kTimeoutActions, timeout_action_name, timeout_action_named);
  check_round_trip(kPositionLimitActions, position_limit_action_name, position_limit_action_named);
  check_round_trip(kTriggers, trigger_name, trigger_named);
  check_round_trip(kSchedulePlans, schedule_plan_name, schedule_plan_named);
  CHECK(names_in(kControlModes) == std::vector<std::string>{"mit", "position", "velocity", "current", "damp", "hold"});
}

TEST_CASE("apply_limits clamps exactly the fields the mode's table entry carries") {
  MotorLimits limits;
  limits.position_min = -1.0F;
  limits.position_max = 1.0F;
  limits.velocity = 2.0F;
  limits.torque = 3.0F;
  limits.current = 4.0F;
  limits.kp = 5.0F;
  limits.kd = 6.0F;
  for (const ControlModeInfo& mode : kControlModes) {
    CAPTURE(std::string(mode.name));
    // Every field beyond every limit (acceleration below its floor of 0).
    Setpoint s;
    s.mode = mode.value;
    for (const SetpointFieldInfo& field : kSetpointFields) {
      s.*field.member = field.value == SetpointField::acceleration ? -1.0F : 1000.0F;
    }
    const LimitResult r = apply_limits(s, limits);
    CHECK(r.clamped == mode.carries);
    for (const SetpointFieldInfo& field : kSetpointFields) {
      CAPTURE(std::string(field.name));
      CHECK((r.setpoint.*field.member != s.*field.member) == carries(mode.value, field.value));
    }
  }
}

TEST_CASE("streamed modes name their firmware run_mode, and mit, damp and hold are type-1 frames") {
  CHECK(run_mode_of(ControlMode::position) == robstride::protocol::run_mode::csp);
  CHECK(run_mode_of(ControlMode::velocity) == robstride::protocol::run_mode::velocity);
  CHECK(run_mode_of(ControlMode::current) == robstride::protocol::run_mode::current);
  for (const ControlMode m : {ControlMode::mit, ControlMode::damp, ControlMode::hold}) {
    CHECK(run_mode_of(m) == robstride::protocol::run_mode::operation_control);
  }
}
