// SPDX-License-Identifier: Apache-2.0
// The frame guard on its own, not through the layers in front of it (the limits, the parameter
// policy): each row is one frame, one envelope and what must reach the motor.
#include <catch2/catch.hpp>

#include <string>

#include "robstride/core/frame_guard.hpp"
#include "robstride/protocol/parameters.hpp"

using namespace robstride;
using core::GuardOutcome;
using core::LimitSide;

namespace {

namespace index = protocol::param_index;

core::FrameEnvelope envelope(LimitSide side, LimitSide approach) {
  core::FrameEnvelope e;
  e.limits.position_min = -1;
  e.limits.position_max = 1;
  e.limits.velocity = 8;
  e.limits.torque = 30;
  e.limits.current = 20;
  e.limits.kp = 200;
  e.limits.kd = 5;
  e.can_timeout_ticks = 4000;
  e.side = side;
  e.approach = approach;
  e.hold_kp = 40;
  e.hold_kd = 2;
  e.pull_kp = 40;  // a joint near the limit: the whole hold kp
  return e;
}

protocol::ParamWrite write_f32(std::uint16_t param, float value) {
  return protocol::ParamWrite{0xFD, 1, param, protocol::pack_param_value(protocol::ParamType::f32, value).value()};
}

float written(const protocol::Message& m) {
  const auto& w = std::get<protocol::ParamWrite>(m);
  return static_cast<float>(protocol::unpack_param_value(protocol::find_parameter(w.index)->type, w.value));
}

}  // namespace

TEST_CASE("MIT frames: what the guard leaves of a push, by where the joint is") {
  struct Row {
    const char* where;
    LimitSide side;
    LimitSide approach;
    protocol::MitCommand in;
    protocol::MitCommand out;
    GuardOutcome outcome;
  };
  const Row rows[] = {
      {"inside, within limits",
       LimitSide::inside,
       LimitSide::inside,
       {1, 0.5F, -3, 10, 1, -20},
       {1, 0.5F, -3, 10, 1, -20},
       GuardOutcome::passed},
      {"inside, over every limit",
       LimitSide::inside,
       LimitSide::inside,
       {1, 3, -9, 900, 9, -99},
       {1, 1, -8, 200, 5, -30},
       GuardOutcome::clamped},
      {"near the lower limit: outward torque and velocity cut, kd raised to the hold's",
       LimitSide::inside,
       LimitSide::below,
       {1, 0.5F, -8, 0, 0, -30},
       {1, 0.5F, 0, 0, 2, 0},
       GuardOutcome::clamped},
      {"near the lower limit: an inward push stays",
       LimitSide::inside,
       LimitSide::below,
       {1, 0.5F, 3, 10, 3, 12},
       {1, 0.5F, 3, 10, 3, 12},
       GuardOutcome::passed},
      {"near the upper limit: outward is positive",
       LimitSide::inside,
       LimitSide::above,
       {1, 0, 8, 0, 0, 30},
       {1, 0, 0, 0, 2, 0},
       GuardOutcome::clamped},
      {"past the lower limit: kp 0 becomes the daemon's pull to the limit",
       LimitSide::below,
       LimitSide::below,
       {1, 0.5F, -8, 0, 0, -30},
       {1, -1, 0, 40, 2, 0},
       GuardOutcome::clamped},
      {"past the upper limit: the client's stiffer pull and inward push give way to it; a stronger kd stays",
       LimitSide::above,
       LimitSide::above,
       {1, 0.2F, -1, 100, 4, -5},
       {1, 1, 0, 40, 4, 0},
       GuardOutcome::clamped},
  };
  for (const Row& row : rows) {
    CAPTURE(std::string(row.where));
    const core::GuardedFrame g = core::guard_frame(row.in, envelope(row.side, row.approach));
    const auto& out = std::get<protocol::MitCommand>(g.frame);
    CHECK(out.position == row.out.position);
    CHECK(out.velocity == row.out.velocity);
    CHECK(out.kp == row.out.kp);
    CHECK(out.kd == row.out.kd);
    CHECK(out.torque == row.out.torque);
    CHECK(g.outcome == row.outcome);
  }
}

TEST_CASE("parameter writes: references near a limit, canTimeout and run_mode, checked by the guard itself") {
  struct Row {
    const char* what;
    LimitSide approach;
    protocol::ParamWrite in;
    GuardOutcome outcome;
    float value;  // what is written, when a write goes out
  };
  const Row rows[] = {
      {"spd_ref inside", LimitSide::inside, write_f32(index::spd_ref, -5), GuardOutcome::passed, -5},
      {"spd_ref outward near the lower limit", LimitSide::below, write_f32(index::spd_ref, -5), GuardOutcome::clamped,
       0},
      {"spd_ref inward near the lower limit", LimitSide::below, write_f32(index::spd_ref, 5), GuardOutcome::passed, 5},
      {"iq_ref outward near the upper limit", LimitSide::above, write_f32(index::iq_ref, 7), GuardOutcome::clamped, 0},
      {"loc_ref past the range", LimitSide::inside, write_f32(index::loc_ref, 4), GuardOutcome::clamped, 1},
      {"limit_torque over the limit", LimitSide::inside, write_f32(index::limit_torque, 60), GuardOutcome::clamped, 30},
      {"canTimeout as configured", LimitSide::inside,
       protocol::ParamWrite{0xFD, 1, index::can_timeout,
                            protocol::pack_param_value(protocol::ParamType::u32, 4000).value()},
       GuardOutcome::passed, 4000},
      {"canTimeout 0: the motor's watchdog off", LimitSide::inside,
       protocol::ParamWrite{0xFD, 1, index::can_timeout,
                            protocol::pack_param_value(protocol::ParamType::u32, 0).value()},
       GuardOutcome::blocked, 0},
      {"run_mode 9: no mode the daemon drives", LimitSide::inside,
       protocol::ParamWrite{0xFD, 1, index::run_mode, protocol::pack_param_value(protocol::ParamType::u8, 9).value()},
       GuardOutcome::blocked, 0},
  };
  for (const Row& row : rows) {
    CAPTURE(std::string(row.what));
    const core::GuardedFrame g = core::guard_frame(row.in, envelope(LimitSide::inside, row.approach));
    CHECK(g.outcome == row.outcome);
    if (row.outcome == GuardOutcome::blocked) {
      const auto* read = std::get_if<protocol::ParamRead>(&g.frame);
      REQUIRE(read != nullptr);  // a harmless frame in the slot, and no acknowledgement of a write
      CHECK(read->index == row.in.index);
    } else {
      CHECK(written(g.frame) == row.value);
    }
  }
}

TEST_CASE("limit sides: the approach band, and the look ahead along the velocity") {
  core::MotorLimits l;
  l.position_min = -1;
  l.position_max = 1;
  CHECK(core::limit_sides(0, 0, 0.1F, l, 0.1F).approach == LimitSide::inside);
  CHECK(core::limit_sides(-0.95F, 0, 0.1F, l, 0.1F).approach == LimitSide::below);
  CHECK(core::limit_sides(-0.95F, 0, 0.1F, l, 0.1F).side == LimitSide::inside);
  CHECK(core::limit_sides(-1.05F, 0, 0.1F, l, 0.1F).side == LimitSide::below);
  CHECK(core::limit_sides(0, -9, 0.1F, l, 0.1F).approach == LimitSide::below);  // there within 0.1 s
  CHECK(core::limit_sides(0, 9, 0.1F, l, 0.1F).approach == LimitSide::above);
  CHECK(core::limit_sides(0, -5, 0.1F, l, 0.1F).approach == LimitSide::inside);  // not yet
  // A band wider than half the range is cut to half: the middle is near neither limit.
  CHECK(core::limit_sides(0, 0, 0, l, 3).approach == LimitSide::inside);
  CHECK(core::limit_sides(0.1F, 0, 0, l, 3).approach == LimitSide::above);
}
