// SPDX-License-Identifier: Apache-2.0
// Admin operations on the bus thread, against simulated motors: each ends
// with ok, timeout, rejected (with the reason) or a motor error.
#include <catch2/catch.hpp>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminDetail;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

core::AdminRequest param_request(AdminOp op, std::uint8_t motor, std::uint16_t param, double value = 0) {
  core::AdminRequest r;
  r.op = op;
  r.motor = motor;
  r.param = param;
  r.value = value;
  return r;
}

constexpr std::uint16_t kLocKp = 0x701E;

// A scan of ids 10..20, started: what is submitted after it waits in the queue.
void start_scan(rig::Rig& rig, std::uint64_t tag) {
  core::AdminRequest scan;
  scan.op = AdminOp::scan;
  scan.tag = tag;
  scan.scan_first = 10;
  scan.scan_last = 20;
  REQUIRE(rig.inbox->submit(scan));
  rig.run(kMs);
}

}  // namespace

TEST_CASE("param get reads the motor's value") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  const auto r = rig.request(param_request(AdminOp::read_param, 1, kLocKp));
  REQUIRE(r);
  CHECK(r->status == AdminStatus::ok);
  CHECK(r->value == Approx(60.0));  // the rs-03 default
  CHECK(core::describe(*r, "knee") == "param get knee: ok: loc_kp (0x701E) = 60");
}

TEST_CASE("param set with verify and store: written, read back, saved to flash") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  auto request = param_request(AdminOp::write_param, 0, kLocKp, 35.5);
  request.verify = true;
  request.store = true;
  const auto r = rig.request(request);
  REQUIRE(r);
  CHECK(r->status == AdminStatus::ok);
  CHECK(r->value == Approx(35.5));
  CHECK(rig.bus.motor(1)->parameters().get(kLocKp) == Approx(35.5));
  CHECK(rig.bus.motor(1)->parameters().flash_value(kLocKp) == Approx(35.5));
  CHECK(core::describe(*r, "hip") == "param set hip: ok: loc_kp (0x701E) = 35.5, read back, stored to flash");
}

TEST_CASE("save is acknowledged by either documented reply") {
  const bool type0 = GENERATE(false, true);
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)},
               [type0](sim::MotorConfig& c) { c.quirks.save_replies_with_type0 = type0; });
  REQUIRE(rig.ready());
  CHECK(rig.simple(AdminOp::save, 0)->status == AdminStatus::ok);
}

TEST_CASE("bad parameter requests are rejected before anything is sent, with the reason") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  const auto too_fast = rig.request(param_request(AdminOp::write_param, 0, 0x7017, 1000.0));  // limit_spd
  REQUIRE(too_fast);
  CHECK(too_fast->status == AdminStatus::rejected);
  CHECK(too_fast->detail == AdminDetail::invalid_value);
  CHECK(core::describe(*too_fast, "hip").find("limit_spd (0x7017)") != std::string::npos);
  CHECK(rig.request(param_request(AdminOp::write_param, 0, 0x7005, 2))->detail == AdminDetail::owned_by_daemon);
  CHECK(rig.request(param_request(AdminOp::write_param, 0, 0x7019, 1))->detail == AdminDetail::invalid_value);
  CHECK(rig.request(param_request(AdminOp::read_param, 0, 0x1234))->detail == AdminDetail::unknown_parameter);
  CHECK(rig.request(param_request(AdminOp::read_param, 7, kLocKp))->detail == AdminDetail::unknown_motor);
}

TEST_CASE("zero needs a disabled motor, then the position reads zero and zero_sta is 1") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, 1));
  rig.run(300 * kMs);
  CHECK(rig.simple(AdminOp::zero, 0)->detail == AdminDetail::motor_enabled);
  REQUIRE(rig.simple(AdminOp::disable, 0)->status == AdminStatus::ok);
  const auto zeroed = rig.simple(AdminOp::zero, 0);
  REQUIRE(zeroed);
  CHECK(zeroed->status == AdminStatus::ok);
  rig.run(10 * kMs);
  CHECK(rig.status(0).position == Approx(0.0).margin(0.01));
  CHECK(rig.bus.motor(1)->parameters().get(0x7029) == 1);
}

TEST_CASE("a zero's own position jump is expected: replies in flight across it trip no implausible-feedback fault") {
  for (const std::int64_t latency_us : {250, 1500, 3000, 4500}) {
    CAPTURE(latency_us);
    rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00, 1000)},
                 [latency_us](sim::MotorConfig& c) { c.quirks.reply_latency_ns = latency_us * 1000; });
    REQUIRE(rig.ready());
    REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
    for (std::uint64_t seq = 1; seq <= 300; ++seq) {
      rig.setpoint(0, rig::mit(1.5F, 20.0F, 1.0F, seq));
      rig.run(1 * kMs);
    }
    REQUIRE(rig.simple(AdminOp::disable, 0)->status == AdminStatus::ok);
    REQUIRE(rig.status(0).position > 1.0F);
    const std::uint64_t implausible_before = rig.status(0).implausible_replies;
    const auto zeroed = rig.simple(AdminOp::zero, 0);
    REQUIRE(zeroed);
    CHECK(zeroed->status == AdminStatus::ok);
    rig.run(200 * kMs);
    CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
    CHECK(rig.status(0).position == Approx(0.0).margin(0.05));
    CHECK(rig.status(0).implausible_replies == implausible_before);
  }
}

TEST_CASE("version returns the firmware version") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  const auto r = rig.simple(AdminOp::version, 1);
  REQUIRE(r);
  CHECK(r->status == AdminStatus::ok);
  CHECK(r->version == rig.bus.motor(2)->config().version);
}

TEST_CASE("scan finds every motor on the bus, configured or not, with its uid and host id") {
  rig::Rig rig;
  sim::MotorConfig stranger = sim::default_motor_config(protocol::Model::rs02, 9);
  stranger.quirks.announce_at_boot = false;
  rig.bus.add_motor(stranger);
  REQUIRE(rig.ready());
  core::AdminRequest r;
  r.op = AdminOp::scan;
  r.scan_first = 1;
  r.scan_last = 20;
  r.host_ids = {0xFD, 0xFF};
  r.host_id_count = 2;
  const auto found = rig.request(r);
  REQUIRE(found);
  CHECK(found->status == AdminStatus::ok);
  REQUIRE(found->found_count == 3);
  CHECK(found->found[0].id == 1);
  CHECK(found->found[1].id == 2);
  CHECK(found->found[2].id == 9);
  CHECK(found->found[2].uid == stranger.uid);
  CHECK(found->found[2].host_id == 0xFD);
  CHECK(found->probed == 3 + 17 * 3);  // the silent ids are tried with both host ids, then in the MIT protocol
  const auto progress = std::count_if(rig.results.begin(), rig.results.end(), [](const core::AdminResult& x) {
    return x.op == AdminOp::scan && x.status == AdminStatus::progress;
  });
  CHECK(progress == found->probed / 16);
  CHECK(rig.status(0).missed_replies == 0);
}

TEST_CASE("set-id moves a motor to a free id, taken ids are refused") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  core::AdminRequest r;
  r.op = AdminOp::set_id;
  r.motor = 0;
  r.new_id = 2;
  CHECK(rig.request(r)->detail == AdminDetail::invalid_id);
  r.new_id = 5;
  const auto moved = rig.request(r);
  REQUIRE(moved);
  CHECK(moved->status == AdminStatus::ok);
  CHECK(rig.bus.motor(5) != nullptr);
  // The daemon follows the motor: it stays online at id 5, answers operations there, and can be moved back.
  rig.run(60 * kMs);
  CHECK(rig.status(0).lifecycle != Lifecycle::offline);
  CHECK(rig.status(0).can_id == 5);
  CHECK(rig.loop->channel(0).settings().id == 5);
  const auto read = rig.request(param_request(AdminOp::read_param, 0, kLocKp));
  REQUIRE(read);
  CHECK(read->status == AdminStatus::ok);
  r.new_id = 1;
  CHECK(rig.request(r)->status == AdminStatus::ok);
  CHECK(rig.bus.motor(1) != nullptr);
  rig.run(60 * kMs);
  CHECK(rig.status(0).lifecycle != Lifecycle::offline);
  CHECK(rig.status(0).can_id == 1);
  CHECK(rig.status(0).missed_in_a_row == 0);
}

TEST_CASE("set-id refuses an id another device on the bus already answers to") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  sim::MotorConfig stranger;
  stranger.id = 7;  // on the bus, not in the configuration
  rig.bus.add_motor(stranger);
  core::AdminRequest r;
  r.op = AdminOp::set_id;
  r.motor = 0;
  r.new_id = 7;
  const auto refused = rig.request(r);
  REQUIRE(refused);
  CHECK(refused->status == AdminStatus::rejected);
  CHECK(refused->detail == AdminDetail::id_answered);
  CHECK(rig.bus.motor(1) != nullptr);  // nothing moved
  CHECK(rig.status(0).can_id == 1);
  CHECK_THAT(core::describe(*refused, "hip"), Catch::Contains("already answers at id 7"));
}

TEST_CASE("an operation on a motor that stops answering ends in a timeout") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  rig.bus.motor(1)->set_silent(true);
  const auto r = rig.request(param_request(AdminOp::read_param, 0, kLocKp));
  REQUIRE(r);
  CHECK(r->status == AdminStatus::timeout);
  CHECK(r->detail == AdminDetail::no_reply);  // 3 attempts, before the motor is even called offline
}

TEST_CASE("start-up configuration writes canTimeout and params, verifies them, and reports drift") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.motor_can_timeout_ms = 150;
  hip.params = {{"loc_kp", 30.0}, {"limit_torque", 10.0}};
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  const auto& params = rig.bus.motor(1)->parameters();
  CHECK(params.get(0x7028) == 3000);  // 150 ms in 1/20000 s
  CHECK(params.get(kLocKp) == Approx(30.0));
  CHECK(params.get(0x700B) == Approx(10.0));
  std::vector<core::AdminResult> drift;
  std::copy_if(rig.results.begin(), rig.results.end(), std::back_inserter(drift),
               [](const core::AdminResult& x) { return x.detail == AdminDetail::config_drift; });
  REQUIRE(drift.size() == 2);
  CHECK(drift[0].param == kLocKp);
  CHECK(drift[0].value == Approx(40.0));
  CHECK(drift[0].expected == Approx(30.0));
  CHECK(core::describe(drift[0], "hip") ==
        "hip: config drift: loc_kp (0x701E) was 40 on the motor, the configuration says 30; writing it");
  // Restarted on the same motors: nothing drifted any more.
  rig.results.clear();
  rig.restart_loop();
  REQUIRE(rig.ready());
  CHECK(std::none_of(rig.results.begin(), rig.results.end(),
                     [](const core::AdminResult& x) { return x.detail == AdminDetail::config_drift; }));
}

namespace {

// Lets the first motor answer once, then holds it silent long enough for its
// start-up configuration to run out of attempts, but not long enough to be
// called offline.
core::AdminResult fail_first_setup(rig::Rig& rig) {
  while (rig.status(0).replies == 0) {
    rig.run(50'000);
  }
  rig.bus.motor(1)->set_silent(true);
  rig.run(20 * kMs);
  rig.bus.motor(1)->set_silent(false);
  REQUIRE(rig.status(0).lifecycle != Lifecycle::offline);
  const auto failed = std::find_if(rig.results.begin(), rig.results.end(),
                                   [](const core::AdminResult& r) { return r.op == AdminOp::configure; });
  REQUIRE(failed != rig.results.end());
  return *failed;
}

}  // namespace

TEST_CASE("a start-up configuration that got no answer is tried again after a pause") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  const core::AdminResult failed = fail_first_setup(rig);
  CHECK(failed.status == AdminStatus::timeout);
  CHECK(failed.retry_in_ms == 100);
  CHECK(core::describe(failed, "hip") ==
        "configure hip: timeout: no answer from the motor after 3 attempts; trying again in 100 ms");
  CHECK_FALSE(rig.status(0).configured);
  REQUIRE(rig.ready());
  CHECK(rig.results.back().op == AdminOp::configure);
  CHECK(rig.results.back().status == AdminStatus::ok);
}

TEST_CASE("the pause between configuration attempts doubles while the motor does not answer them") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  fail_first_setup(rig);
  // Answers its polls, never its parameter frames: each attempt fails.
  rig.bus.motor(1)->set_deaf_to_parameters(true);
  rig.run(1000 * kMs);
  std::vector<std::uint32_t> pauses;
  for (const auto& r : rig.results) {
    if (r.op == AdminOp::configure) {
      pauses.push_back(r.retry_in_ms);
    }
  }
  CHECK(pauses == std::vector<std::uint32_t>{100, 200, 400, 800});
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
}

TEST_CASE("an enable for a motor waiting out a configuration pause configures it first") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  fail_first_setup(rig);
  REQUIRE_FALSE(rig.status(0).configured);
  const auto enabled = rig.simple(AdminOp::enable, 0);
  REQUIRE(enabled);
  CHECK(enabled->status == AdminStatus::ok);
  CHECK(rig.status(0).configured);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
}

TEST_CASE("a full request queue says so instead of growing") {
  rig::Rig rig;
  core::AdminRequest r = param_request(AdminOp::read_param, 0, kLocKp);
  std::size_t accepted = 0;
  for (int i = 0; i < 40; ++i) {
    accepted += rig.inbox->submit(r) ? 1U : 0U;
  }
  CHECK(accepted == core::AdminQueues::kRequestCapacity);
}

TEST_CASE("admin operations interleaved with a 1 kHz loop cost no slot, no reply and no period") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00, 1000), rig::motor("knee", 2, protocol::Model::rs03, 1000)});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
  const core::BusLoopStats before = rig.snapshot().stats;
  const std::uint64_t missed_before = rig.status(0).missed_replies + rig.status(1).missed_replies;
  const std::int64_t start = rig.now;
  std::size_t ok = 0;
  std::uint64_t seq = 0;
  for (int i = 0; i < 40; ++i) {
    auto write = param_request(AdminOp::write_param, static_cast<std::uint8_t>(i % 2), kLocKp, 30.0 + i);
    write.verify = true;
    REQUIRE(rig.inbox->submit(write));
    REQUIRE(rig.inbox->submit(param_request(AdminOp::read_param, static_cast<std::uint8_t>(i % 2), 0x7019)));
    for (int k = 0; k < 10; ++k) {
      rig.setpoint(0, rig::mit(0.2F, 10.0F, 0.5F, ++seq));
      rig.setpoint(1, rig::mit(-0.2F, 10.0F, 0.5F, seq));
      rig.run(kMs);
    }
  }
  rig.run(20 * kMs);
  for (const auto& r : rig.results) {
    ok += r.status == AdminStatus::ok && (r.op == AdminOp::write_param || r.op == AdminOp::read_param) ? 1U : 0U;
  }
  const core::BusLoopStats& after = rig.snapshot().stats;
  const auto slots = static_cast<std::uint64_t>((rig.now - start) / kMs) * 2;
  CHECK(ok == 80);
  CHECK(after.overruns == before.overruns);
  CHECK(after.frames_sent - before.frames_sent >= slots - 2);  // one frame per slot, never more
  CHECK(after.frames_sent - before.frames_sent <= slots + 2);
  CHECK(after.admin_slots - before.admin_slots == 40 * 2 + 40);  // write + read-back, read
  CHECK(rig.status(0).missed_replies + rig.status(1).missed_replies == missed_before);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(1).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(0).timeouts == 0);
}

TEST_CASE("stores are held to the flash-wear guard: one per interval, and a budget per hour") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.store_min_interval_ms = 1000;
  hip.stores_per_hour = 3;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  auto store = param_request(AdminOp::write_param, 0, kLocKp, 20);
  store.store = true;
  REQUIRE(rig.request(store)->status == AdminStatus::ok);

  const auto too_soon = rig.request(store);
  REQUIRE(too_soon);
  CHECK(too_soon->status == AdminStatus::busy);
  CHECK(too_soon->detail == AdminDetail::flash_wear_guard);
  CHECK(core::describe(*too_soon, "hip") == "param set hip: busy: flash-wear guard, next store allowed in 1 s");
  CHECK(rig.simple(AdminOp::save, 0)->status == AdminStatus::busy);
  auto unstored = param_request(AdminOp::write_param, 0, kLocKp, 21);
  CHECK(rig.request(unstored)->status == AdminStatus::ok);  // a write without store is not limited

  rig.run(1000 * kMs);
  CHECK(rig.simple(AdminOp::save, 0)->status == AdminStatus::ok);
  rig.run(1000 * kMs);
  CHECK(rig.simple(AdminOp::save, 0)->status == AdminStatus::ok);
  rig.run(1000 * kMs);
  const auto spent = rig.simple(AdminOp::save, 0);
  CHECK(spent->status == AdminStatus::busy);
  CHECK(spent->retry_in_ms > 60'000);  // the hour's budget of 3 is spent: one comes back every 20 min
  int stored = 0;
  for (int i = 0; i < 1000; ++i) {
    stored += rig.request(store)->status == AdminStatus::ok ? 1 : 0;
  }
  CHECK(stored == 0);
  CHECK(rig.status(0).stores == 3);
  CHECK(rig.bus.motor(1)->parameters().saves() == 3);
}

TEST_CASE("a disable is acted on at once, while a scan of every id and a queue of requests wait") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  core::AdminRequest scan;
  scan.op = AdminOp::scan;
  scan.tag = 900;
  REQUIRE(rig.inbox->submit(scan));
  for (std::uint64_t tag = 901; tag < 920; ++tag) {
    auto read = param_request(AdminOp::read_param, 1, kLocKp);
    read.tag = tag;
    REQUIRE(rig.inbox->submit(read));
  }
  rig.run(20 * kMs);
  const auto disabled = rig.simple(AdminOp::disable, 0);
  REQUIRE(disabled);
  CHECK(disabled->status == AdminStatus::ok);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  const bool scan_done = std::any_of(rig.results.begin(), rig.results.end(), [](const core::AdminResult& r) {
    return r.tag == 900 && r.status != AdminStatus::progress;
  });
  CHECK_FALSE(scan_done);  // 127 ids take far longer than the disable did
}

TEST_CASE("a disable sent after an enable is never overtaken by it: the motor ends disabled") {
  // Disables jump the queue; an enable queued (or running) before one must not run after it.
  const bool queued_behind = GENERATE(false, true);
  rig::Rig rig;
  REQUIRE(rig.ready());
  if (queued_behind) {
    start_scan(rig, 800);  // keeps the enable waiting in the queue while the disable is served
  }
  core::AdminRequest enable;
  enable.op = AdminOp::enable;
  enable.motor = 0;
  enable.tag = 801;
  core::AdminRequest disable = enable;
  disable.op = AdminOp::disable;
  disable.tag = 802;
  REQUIRE(rig.inbox->submit(enable));
  REQUIRE(rig.inbox->submit(disable));
  const auto final_of = [&rig](std::uint64_t tag) -> std::optional<core::AdminResult> {
    for (const auto& r : rig.results) {
      if (r.tag == tag && r.status != AdminStatus::progress) {
        return r;
      }
    }
    return std::nullopt;
  };
  for (int i = 0; i < 5000 && !(final_of(801) && final_of(802) && (!queued_behind || final_of(800))); ++i) {
    rig.run(kMs);
  }
  REQUIRE(final_of(801));
  REQUIRE(final_of(802));
  CHECK(final_of(802)->status == AdminStatus::ok);
  CHECK(final_of(801)->status == AdminStatus::rejected);
  CHECK(final_of(801)->detail == AdminDetail::superseded);
  CHECK_THAT(core::describe(*final_of(801), "hip"), Catch::Contains("a later disable or e-stop"));
  rig.run(50 * kMs);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  CHECK_FALSE(core::is_enabled_state(rig.status(0).lifecycle));
  // A later enable is the operator's new decision: it runs.
  CHECK(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
}

TEST_CASE("an enable queued before an e-stop does not run after its release") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  start_scan(rig, 700);
  core::AdminRequest enable;
  enable.op = AdminOp::enable;
  enable.motor = 0;
  enable.tag = 701;
  REQUIRE(rig.inbox->submit(enable));
  rig.inbox->request_estop(true);
  rig.run(5 * kMs);
  rig.inbox->request_estop(false);
  std::optional<core::AdminResult> result;
  for (int i = 0; i < 5000 && !result; ++i) {
    rig.run(kMs);
    for (const auto& r : rig.results) {
      if (r.tag == 701 && r.status != AdminStatus::progress) {
        result = r;
      }
    }
  }
  REQUIRE(result);
  CHECK(result->detail == AdminDetail::superseded);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("a reload's lower limits are in force at the next step, whatever runs or waits") {
  // A reload must not wait behind an enable in progress, a scan or a full queue: the mode-entry writes
  // of an enable that runs meanwhile carry the new limit, not the one the reload replaced.
  const bool behind_scan = GENERATE(false, true);
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.mode = core::ControlMode::position;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  if (behind_scan) {
    start_scan(rig, 600);
  }
  core::AdminRequest enable;
  enable.op = AdminOp::enable;
  enable.motor = 0;
  enable.tag = 601;
  REQUIRE(rig.inbox->submit(enable));
  if (behind_scan) {
    auto read = param_request(AdminOp::read_param, 0, kLocKp);
    while (rig.inbox->submit(read)) {
    }
  }
  static_cast<void>(rig.sniffed_requests());
  core::AdminRequest reload;
  reload.op = AdminOp::set_limits;
  reload.motor = 0;
  reload.tag = 602;
  reload.limits = rig.loop->channel(0).settings().limits;
  reload.limits.torque /= 3;
  reload.command_timeout_ms = 20;
  REQUIRE(rig.inbox->submit(reload));
  rig.run(kMs);
  CHECK(rig.loop->channel(0).settings().limits.torque == reload.limits.torque);
  const auto final_of = [&rig](std::uint64_t tag) {
    return std::find_if(rig.results.begin(), rig.results.end(), [tag](const core::AdminResult& r) {
      return r.tag == tag && r.status != AdminStatus::progress;
    });
  };
  REQUIRE(final_of(602) != rig.results.end());
  CHECK(final_of(602)->status == AdminStatus::ok);
  int torque_writes = 0;
  for (std::uint64_t seq = 1; seq < 5000 && final_of(601) == rig.results.end(); ++seq) {
    rig.setpoint(0, rig::position(0.1F, seq));
    rig.run(kMs);
    for (const auto& frame : rig.sniffed_requests()) {
      const auto* write = std::get_if<protocol::ParamWrite>(&frame);
      if (write != nullptr && write->index == protocol::param_index::limit_torque) {
        ++torque_writes;
        CHECK(protocol::unpack_param_value(protocol::ParamType::f32, write->value) <= Approx(reload.limits.torque));
      }
    }
  }
  REQUIRE(final_of(601) != rig.results.end());
  CHECK(final_of(601)->status == AdminStatus::ok);
  CHECK(torque_writes >= 1);  // the enable's mode entry wrote limit_torque
}
