// SPDX-License-Identifier: Apache-2.0
// The one plan both executors run (the daemon's bus thread and robstridectl
// --direct): which frames an operation sends, what answers each, what is checked.
#include <catch2/catch.hpp>

#include "robstride/core/admin_plan.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/protocol/firmware.hpp"

using namespace robstride;
using core::AdminCheck;
using core::AdminDetail;
using core::AdminExpect;
using core::AdminOp;
using core::KnownState;
namespace rp = protocol;
namespace index = rp::param_index;

namespace {

struct Fixture {
  core::MotorSettings motor;
  std::array<std::uint8_t, 2> ids{5, 6};
  core::AdminPlan plan;

  Fixture() {
    motor.id = 5;
    motor.spec = rp::model_spec(rp::Model::rs03);
    motor.limits = core::limits_from_ranges(motor.spec.ranges);
    motor.limits.velocity = 6;
  }
  const core::AdminPlan& run(const core::AdminRequest& request, KnownState state, bool unguarded = false) {
    core::AdminTarget target;
    target.host_id = 0xFD;
    target.motor = &motor;
    target.state = state;
    target.ids_in_use = ids;
    target.unguarded = unguarded;
    core::plan_admin(request, target, plan);
    return plan;
  }
};

core::AdminRequest request(AdminOp op, std::uint16_t param = 0, double value = 0) {
  core::AdminRequest r;
  r.op = op;
  r.param = param;
  r.value = value;
  return r;
}

bool is_stop(const core::AdminStep& step) { return std::holds_alternative<rp::Stop>(step.frame); }

rp::ParamReadReply read_reply(std::uint16_t param, float value) {
  rp::ParamReadReply reply{5, 0xFD, param, 0, {}};
  reply.value = rp::pack_param_value(rp::find_parameter(param)->type, value).value();
  return reply;
}

}  // namespace

TEST_CASE("a zero is refused on an enabled motor, and begins with a stop where the state is unknown") {
  Fixture f;
  CHECK(f.run(request(AdminOp::zero), KnownState::enabled).refused);
  CHECK(f.plan.refusal.detail == AdminDetail::motor_enabled);

  const auto& known = f.run(request(AdminOp::zero), KnownState::disabled);
  REQUIRE_FALSE(known.refused);
  REQUIRE(known.count == 3);
  CHECK(std::holds_alternative<rp::SetZero>(known.steps[0].frame));

  const auto& unknown = f.run(request(AdminOp::zero), KnownState::unknown);
  REQUIRE(unknown.count == 4);
  CHECK(is_stop(unknown.steps[0]));
  CHECK(unknown.steps[3].check == AdminCheck::verify);
  CHECK(unknown.steps[3].param == index::zero_sta);
}

TEST_CASE("a write of a daemon-owned parameter is refused unless the guard is disabled") {
  Fixture f;
  const auto& refused = f.run(request(AdminOp::write_param, index::can_timeout, 0), KnownState::unknown);
  CHECK(refused.refused);
  CHECK(refused.refusal.detail == AdminDetail::owned_by_daemon);
  const auto& unguarded = f.run(request(AdminOp::write_param, index::can_timeout, 0), KnownState::unknown, true);
  REQUIRE_FALSE(unguarded.refused);
  CHECK(std::holds_alternative<rp::ParamWrite>(unguarded.steps[0].frame));
}

TEST_CASE("a limit parameter above the configured limit is refused with the limit") {
  Fixture f;
  const auto& plan = f.run(request(AdminOp::write_param, index::limit_spd, 15), KnownState::disabled);
  CHECK(plan.refused);
  CHECK(plan.refusal.detail == AdminDetail::beyond_limit);
  CHECK(plan.refusal.expected == Approx(6));
  CHECK(plan.refusal.value == Approx(15));
}

TEST_CASE("a zero-frame parameter is written to a stopped motor only") {
  Fixture f;
  CHECK(f.run(request(AdminOp::write_param, index::add_offset, 0.5), KnownState::enabled).refusal.detail ==
        AdminDetail::motor_enabled);
  const auto& unknown = f.run(request(AdminOp::write_param, index::add_offset, 0.5), KnownState::unknown);
  REQUIRE(unknown.count == 2);
  CHECK(is_stop(unknown.steps[0]));
  CHECK(f.run(request(AdminOp::write_param, index::add_offset, 0.5), KnownState::disabled).count == 1);
}

TEST_CASE("set-id refuses an id in use, and waits for the answer from the new id") {
  Fixture f;
  auto r = request(AdminOp::set_id);
  r.new_id = 6;
  CHECK(f.run(r, KnownState::disabled).refusal.detail == AdminDetail::invalid_id);
  r.new_id = 5;
  CHECK(f.run(r, KnownState::disabled).refusal.detail == AdminDetail::invalid_id);
  r.new_id = 0;
  CHECK(f.run(r, KnownState::disabled).refusal.detail == AdminDetail::invalid_id);
  r.new_id = 9;
  const auto& plan = f.run(r, KnownState::disabled);
  REQUIRE(plan.count == 5);
  CHECK(plan.needs_every_id);
  // The motor's uid, from its own id: the answer from the new id must carry it.
  CHECK(std::holds_alternative<rp::GetDeviceId>(plan.steps[0].frame));
  CHECK(plan.steps[0].reply_from == 5);
  CHECK(plan.steps[0].check == core::AdminCheck::record_uid);
  // A probe of the new id: a device that answers there (one the configuration does not list) refuses it.
  CHECK(plan.steps[1].expect == AdminExpect::silence);
  CHECK(plan.steps[1].reply_from == 9);
  CHECK(core::answers(plan.steps[1], 9, rp::DeviceIdReply{9, {}}));
  CHECK(std::holds_alternative<rp::GetDeviceId>(plan.steps[1].frame));
  // The set-id, answered from the new id with the same uid.
  CHECK(std::holds_alternative<rp::SetCanId>(plan.steps[2].frame));
  CHECK(plan.steps[2].reply_from == 9);
  CHECK(plan.steps[2].check == core::AdminCheck::same_uid);
  CHECK(core::answers(plan.steps[2], 9, rp::DeviceIdReply{9, {}}));
  CHECK_FALSE(core::answers(plan.steps[2], 5, rp::DeviceIdReply{5, {}}));
  // And the old id silent: a motor still answering there did not move, whoever answered from the new one.
  CHECK(plan.steps[3].expect == AdminExpect::silence);
  CHECK(plan.steps[3].reply_from == 5);
  CHECK(plan.steps[3].check == core::AdminCheck::moved_away);
  // When the set-id's own answer never came: the new id asked again, answered with the same uid.
  CHECK(std::holds_alternative<rp::GetDeviceId>(plan.steps[4].frame));
  CHECK(plan.steps[4].reply_from == 9);
  CHECK(plan.steps[4].check == core::AdminCheck::found_late);
  core::AdminResult result;
  result.uid = rp::Uid{1, 2, 3, 4, 5, 6, 7, 8};
  CHECK(core::judge_reply(plan.steps[2], rp::DeviceIdReply{9, result.uid}, result).outcome == core::StepOutcome::done);
  CHECK(core::judge_reply(plan.steps[2], rp::DeviceIdReply{9, rp::Uid{}}, result).outcome == core::StepOutcome::failed);
  CHECK(result.detail == AdminDetail::uid_mismatch);
  CHECK(core::judge_reply(plan.steps[3], rp::DeviceIdReply{5, {}}, result).outcome == core::StepOutcome::failed);
  CHECK(result.detail == AdminDetail::id_not_moved);
}

TEST_CASE("the start-up configuration writes the watchdog, checks params for drift, and ends with run_mode") {
  Fixture f;
  f.motor.params = {{"loc_kp", 30}};
  f.motor.motor_can_timeout_ms = 200;
  const auto& plan = f.run(request(AdminOp::configure), KnownState::disabled);
  REQUIRE(plan.count == 7);
  CHECK(plan.steps[1].param == index::can_timeout);
  CHECK(plan.steps[1].expected == Approx(rp::can_timeout_ticks(200)));
  CHECK(plan.steps[2].check == AdminCheck::drift);
  CHECK(plan.steps[6].check == AdminCheck::adopt_run_mode);

  f.motor.params.assign(core::kMaxParamsPerMotor + 1, {"loc_kp", 30});
  CHECK(f.run(request(AdminOp::configure), KnownState::disabled).refused);
}

TEST_CASE("a save is answered by a status reply or by the device-id frame motors in the field send") {
  core::AdminStep save{rp::Save{0xFD, 5}, AdminExpect::save_ack, AdminCheck::none, 0, 0, 5};
  CHECK(core::answers(save, 5, rp::Feedback{5, 0xFD}));
  CHECK(core::answers(save, 5, rp::DeviceIdReply{5, {}}));
  rp::Feedback report{5, 0xFD};
  report.active_report = true;
  CHECK_FALSE(core::answers(save, 5, report));
  CHECK_FALSE(core::answers(save, 6, rp::Feedback{6, 0xFD}));
}

TEST_CASE("a read is answered only by the reply for its own parameter, and checked") {
  Fixture f;
  auto r = request(AdminOp::write_param, index::loc_kp, 40);
  r.verify = true;
  const auto& plan = f.run(r, KnownState::disabled);
  REQUIRE(plan.count == 2);
  const core::AdminStep& read = plan.steps[1];
  CHECK_FALSE(core::answers(read, 5, read_reply(index::spd_kp, 40)));
  REQUIRE(core::answers(read, 5, read_reply(index::loc_kp, 40)));

  core::AdminResult ok;
  CHECK(core::judge_reply(read, read_reply(index::loc_kp, 40), ok).outcome == core::StepOutcome::done);
  CHECK(ok.verified);

  core::AdminResult mismatch;
  CHECK(core::judge_reply(read, read_reply(index::loc_kp, 30), mismatch).outcome == core::StepOutcome::failed);
  CHECK(mismatch.detail == AdminDetail::verify_mismatch);
  CHECK(mismatch.value == Approx(30));
  CHECK(mismatch.expected == Approx(40));

  auto failed_reply = read_reply(index::loc_kp, 40);
  failed_reply.status = 1;
  core::AdminResult failed;
  core::judge_reply(read, failed_reply, failed);
  CHECK(failed.detail == AdminDetail::read_failed);
}

TEST_CASE("a mode switch that did not take is mode_switch_failed, and a drifted param is reported and goes on") {
  Fixture f;
  auto r = request(AdminOp::set_mode);
  r.mode = core::ControlMode::velocity;
  const auto& plan = f.run(r, KnownState::unknown);
  REQUIRE(plan.count == 3);
  CHECK(is_stop(plan.steps[0]));
  core::AdminResult result;
  CHECK(core::judge_reply(plan.steps[2], read_reply(index::run_mode, 0), result).outcome == core::StepOutcome::failed);
  CHECK(result.detail == AdminDetail::mode_switch_failed);

  const core::AdminStep drift{
      rp::ParamRead{0xFD, 5, index::loc_kp}, AdminExpect::read, AdminCheck::drift, index::loc_kp, 30, 5};
  core::AdminResult untouched;
  const auto verdict = core::judge_reply(drift, read_reply(index::loc_kp, 45), untouched);
  CHECK(verdict.outcome == core::StepOutcome::drift);
  CHECK(verdict.value == Approx(45));
  CHECK(untouched.status == core::AdminStatus::ok);
}

TEST_CASE("an enable answered with a fault, and a clear-fault that did not clear, fail with their reasons") {
  Fixture f;
  rp::Feedback faulted{5, 0xFD};
  faulted.faults = 0x04;
  core::AdminResult enable;
  core::judge_reply(f.run(request(AdminOp::enable), KnownState::unknown).steps[0], faulted, enable);
  CHECK(enable.detail == AdminDetail::motor_fault);
  core::AdminResult clear;
  core::judge_reply(f.run(request(AdminOp::clear_fault), KnownState::unknown).steps[0], faulted, clear);
  CHECK(clear.detail == AdminDetail::fault_persists);
}

TEST_CASE("a scan tally keeps each id once, inside the asked range, sorted at the end") {
  const core::ScanTally tally(3, 9);
  core::AdminResult result;
  CHECK(tally.record(result, core::ScanFound{7, 0xFD, {}}));
  CHECK_FALSE(tally.record(result, core::ScanFound{7, 0xAA, {}}));
  CHECK_FALSE(tally.record(result, core::ScanFound{2, 0xFD, {}}));
  CHECK_FALSE(tally.record(result, core::ScanFound{10, 0xFD, {}}));
  CHECK(tally.record(result, core::ScanFound{4, 0xFD, {}}));
  core::ScanTally::sort(result);
  REQUIRE(result.found_count == 2);
  CHECK(result.found[0].id == 4);
  CHECK(result.found[1].id == 7);
}
