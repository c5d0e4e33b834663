// SPDX-License-Identifier: Apache-2.0
// The safety envelope (docs/safety.md), tried the way a careless or hostile
// user would: each case is one attempt to leave it, on simulated time against
// simulated motors, and asserts positions, counts and states.
#include <catch2/catch.hpp>

#include <random>

#include "robstride/core/frame_guard.hpp"
#include "sim_rig.hpp"

using namespace robstride;
using core::AdminDetail;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

namespace index = protocol::param_index;

core::AdminRequest write_request(std::uint8_t motor, std::uint16_t param, double value) {
  core::AdminRequest r;
  r.op = AdminOp::write_param;
  r.motor = motor;
  r.param = param;
  r.value = value;
  r.verify = true;
  return r;
}

// A frame another node puts on the bus: a type-2 reply from `motor` to `host` at `position`.
void forge_feedback(rig::Rig& rig, std::uint8_t motor, std::uint8_t host, float position) {
  protocol::Feedback fb;
  fb.motor_id = motor;
  fb.host_id = host;
  fb.mode = protocol::MotorMode::run;
  fb.position = position;
  const auto frame = protocol::encode(fb, protocol::model_spec(protocol::Model::rs00).ranges);
  REQUIRE(frame.ok());
  REQUIRE(rig.sniffer->send(frame.value()) == can::SendStatus::sent);
}

std::size_t events_with(const rig::Rig& rig, core::Reason reason) {
  return static_cast<std::size_t>(
      std::count_if(rig.events.begin(), rig.events.end(),
                    [reason](const core::BusMotorEvent& e) { return e.event.reason == reason; }));
}

float max_position_of_sim(rig::Rig& rig, std::uint8_t id, std::int64_t ns, const std::function<void()>& each_ms) {
  float highest = -1e9F;
  for (std::int64_t t = 0; t < ns; t += kMs) {
    if (each_ms) {
      each_ms();
    }
    rig.run(kMs);
    highest = std::max(highest, static_cast<float>(rig.bus.motor(id)->position()));
  }
  return highest;
}

}  // namespace

TEST_CASE("observation 1: canTimeout 0 is refused, naming the config key, and the motor keeps its watchdog") {
  rig::Rig rig({rig::motor("shoulder", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  const double configured = rig.bus.motor(1)->parameters().get(index::can_timeout);
  CHECK(configured == 4000);  // 200 ms
  const auto r = rig.request(write_request(0, index::can_timeout, 0));
  REQUIRE(r);
  CHECK(r->status == AdminStatus::rejected);
  CHECK(r->detail == AdminDetail::owned_by_daemon);
  CHECK_THAT(core::describe(*r, "shoulder"), Catch::Contains("motor_can_timeout_ms in the configuration"));
  CHECK(rig.bus.motor(1)->parameters().get(index::can_timeout) == configured);
}

TEST_CASE("observation 1: a canTimeout changed behind the daemon's back is found and written again") {
  rig::Rig rig({rig::motor("shoulder", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  const auto bytes = protocol::pack_param_value(protocol::ParamType::u32, 0).value();
  const auto frame = protocol::encode(protocol::ParamWrite{0xAA, 1, index::can_timeout, bytes}, {});
  REQUIRE(rig.sniffer->send(frame.value()) == can::SendStatus::sent);
  rig.run(kMs);
  REQUIRE(rig.bus.motor(1)->parameters().get(index::can_timeout) == 0);
  for (std::uint64_t seq = 1; seq <= 300 && rig.bus.motor(1)->parameters().get(index::can_timeout) == 0; ++seq) {
    rig.setpoint(0, rig::mit(0.0F, 5.0F, 0.5F, seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.bus.motor(1)->parameters().get(index::can_timeout) == 4000);
  CHECK(rig.status(0).param_drifts == 1);
  CHECK(events_with(rig, core::Reason::param_drift) == 1);
}

TEST_CASE("observation 2: limit_spd above limits.velocity is refused, one written behind the daemon is undone") {
  auto elbow = rig::motor("elbow", 2, protocol::Model::rs00);
  elbow.mode = core::ControlMode::position;
  elbow.limits.velocity = 6.0F;
  rig::Rig rig({elbow});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  const auto r = rig.request(write_request(0, index::limit_spd, 30));
  REQUIRE(r);
  CHECK(r->detail == AdminDetail::beyond_limit);
  CHECK_THAT(core::describe(*r, "elbow"),
             Catch::Contains("limit_spd (0x7017) 30 is above the configured limit 6 (limits.velocity"));
  CHECK(rig.request(write_request(0, index::limit_spd, 4))->status == AdminStatus::ok);  // inside: allowed
  // Another tool raises it on the wire; the daemon's read-back finds it and writes its own value again.
  const auto bytes = protocol::pack_param_value(protocol::ParamType::f32, 30).value();
  REQUIRE(rig.sniffer->send(protocol::encode(protocol::ParamWrite{0xAA, 2, index::limit_spd, bytes}, {}).value()) ==
          can::SendStatus::sent);
  rig.run(kMs);
  CHECK(rig.bus.motor(2)->parameters().get(index::limit_spd) == Approx(30));
  float fastest_after = 0;
  for (std::uint64_t seq = 1; seq <= 400; ++seq) {
    rig.setpoint(0, rig::position(seq % 100 < 50 ? 2.0F : -2.0F, seq));
    rig.run(10 * kMs);
    if (seq > 200) {  // the read-back cycle (three parameters, one per 400 ms) has found it by then
      fastest_after = std::max(fastest_after, std::fabs(rig.status(0).velocity));
    }
  }
  CHECK(rig.bus.motor(2)->parameters().get(index::limit_spd) == Approx(6.0));
  CHECK(rig.status(0).param_drifts >= 1);
  CHECK(fastest_after < 8.0F);  // the limit is 6; the motor's own tracking overshoots it a little
  CHECK(fastest_after > 5.0F);
}

TEST_CASE("observation 3: loc_ref over DDS is refused, admin frames never move a CSP motor outside its limits") {
  auto elbow = rig::motor("elbow", 2, protocol::Model::rs00);
  elbow.mode = core::ControlMode::position;
  elbow.limits.position_min = -2.5F;
  elbow.limits.position_max = 2.5F;
  rig::Rig rig({elbow});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  for (const double value : {100.0, 1.0}) {
    const auto r = rig.request(write_request(0, index::loc_ref, value));
    REQUIRE(r);
    CHECK(r->detail == AdminDetail::owned_by_daemon);
    CHECK_THAT(core::describe(*r, "elbow"), Catch::Contains("send a position setpoint"));
  }
  // The frame check on its own, should a frame ever be built that asks for more.
  const auto bytes = protocol::pack_param_value(protocol::ParamType::f32, 100).value();
  const auto guarded =
      core::guard_frame(protocol::ParamWrite{0xFD, 2, index::loc_ref, bytes}, rig.loop->channel(0).envelope());
  CHECK(guarded.outcome == core::GuardOutcome::clamped);
  CHECK(protocol::unpack_param_value(protocol::ParamType::f32, std::get<protocol::ParamWrite>(guarded.frame).value) ==
        Approx(2.5));
  std::uint64_t seq = 0;
  const float highest =
      max_position_of_sim(rig, 2, 500 * kMs, [&rig, &seq] { rig.setpoint(0, rig::position(0.0F, ++seq)); });
  CHECK(highest < 0.1F);
}

TEST_CASE("observation 4: feedback to another host id is not the motor's, an implausible jump is never a hold target") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_min = -1.0F;
  hip.limits.position_max = 1.0F;
  hip.on_timeout = core::TimeoutAction::hold;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    rig.setpoint(0, rig::mit(0.2F, 10.0F, 0.5F, seq));
    rig.run(2 * kMs);
  }
  // To host 0xAA: not this daemon's.
  for (int i = 0; i < 10; ++i) {
    forge_feedback(rig, 1, 0xAA, 11.0F);
    rig.run(kMs);
  }
  CHECK(rig.snapshot().stats.untrusted_frames >= 10);
  CHECK(rig.status(0).position < 1.0F);
  // To the daemon's own host id, between the motor's real replies: a jump it cannot make.
  for (int i = 0; i < 5; ++i) {
    forge_feedback(rig, 1, 0xFD, 11.0F);
    rig.run(2 * kMs);
  }
  CHECK(rig.status(0).implausible_replies >= 5);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  // The controller goes quiet: hold holds where the motor really is, inside the limits.
  static_cast<void>(rig.sniffed_requests());
  rig.run(60 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  const auto real = static_cast<float>(rig.bus.motor(1)->position());
  std::size_t holds = 0;
  for (const auto& m : rig.sniffed_requests()) {
    if (const auto* mit = std::get_if<protocol::MitCommand>(&m)) {
      ++holds;
      CHECK(mit->position <= 1.0F);
      CHECK(mit->position == Approx(real).margin(0.05));
    }
  }
  CHECK(holds > 10);
  CHECK(real < 0.5F);
}

TEST_CASE("observation 4: several implausible replies in a row are a fault, clear-fault starts a new track") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  rig.run(10 * kMs);
  for (int i = 0; i < 3; ++i) {
    forge_feedback(rig, 1, 0xFD, 9.0F);
    rig.now += 200'000;  // on the wire and taken before the motor's next real reply, 2 ms on
    rig.bus.run_until(rig.now);
    rig.loop->step(rig.now);
  }
  rig.collect();
  CHECK(rig.status(0).lifecycle == Lifecycle::fault);
  CHECK(events_with(rig, core::Reason::implausible_feedback) == 1);
  CHECK(rig.simple(AdminOp::clear_fault, 0)->status == AdminStatus::ok);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
}

TEST_CASE("observation 5: an MIT velocity drive with kp 0 is braked before the position limit") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_min = -1.0F;
  hip.limits.position_max = 1.0F;
  hip.limits.kd = 5.0F;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  std::uint64_t seq = 0;
  const auto drive = [&rig, &seq] {
    core::Setpoint s;
    s.mode = core::ControlMode::mit;
    s.velocity = 8.0F;
    s.kd = 5.0F;
    s.sequence = ++seq;
    rig.setpoint(0, s);
  };
  const float highest = max_position_of_sim(rig, 1, 3000 * kMs, drive);
  // Heading for the limit, the outward velocity is cut and the hold's kd brakes: it stops short.
  CHECK(highest <= 1.0F);
  CHECK(highest > 1.0F - hip.position_limit_approach - 0.2F);
  CHECK(rig.status(0).guard_clamped > 0);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
}

TEST_CASE("observation 5: on_position_limit disable stops the motor when it leaves the limits") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_min = -1.0F;
  hip.limits.position_max = 1.0F;
  hip.on_position_limit = core::PositionLimitAction::disable;
  hip.mode = core::ControlMode::velocity;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  for (std::uint64_t seq = 1; seq <= 2000 && rig.status(0).lifecycle == Lifecycle::enabled; ++seq) {
    rig.setpoint(0, rig::velocity(3.0F, seq));
    rig.run(kMs);
  }
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  rig.run(10 * kMs);  // the stop goes out in the next slot
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  CHECK(rig.bus.motor(1)->position() < 1.0F + hip.position_limit_margin + 0.2F);
}

TEST_CASE("observation 6: a bus loop refuses more motors than it can serve instead of leaving one without a channel") {
  std::vector<core::MotorSettings> motors;
  for (std::uint8_t id = 1; id <= core::kMaxMotorsPerBus + 1; ++id) {
    motors.push_back(rig::motor("m" + std::to_string(id), id, protocol::Model::rs00, 10));
  }
  core::BusSettings settings;
  settings.name = "big";
  settings.motors = motors;
  ManualClock clock;
  sim::SimBus bus{sim::SimBusConfig{}, clock};
  auto port = bus.connect("daemon");
  CHECK_THROWS_WITH(core::BusLoop(settings, *port, 0), Catch::Contains("33 motors; one bus loop serves at most 32"));
}

TEST_CASE("observation 9: a babbling node latches no fault, a second device answering as the same id is reported") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  std::mt19937 random(12);
  // Random frames of every reply type, to any host id: the ones a babbling node gets decoded as.
  constexpr std::array<std::uint32_t, 5> kReplyTypes{0, 2, 17, 21, 24};
  for (int i = 0; i < 2000; ++i) {
    protocol::CanFrame f;
    f.extended = true;
    f.id = (kReplyTypes[random() % kReplyTypes.size()] << 24) | (random() & 0xFFFFFFU);
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(random());
    }
    static_cast<void>(rig.sniffer->send(f));
    rig.run(kMs);
  }
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK(rig.status(0).fault_bits == 0);
  CHECK(rig.status(0).fault_word == 0);
  // Now something answers every request to id 1 a second time, from where the motor is.
  for (int i = 0; i < 200; ++i) {
    rig.run(2 * kMs);
    forge_feedback(rig, 1, 0xFD, static_cast<float>(rig.bus.motor(1)->position()));
  }
  CHECK(rig.status(0).duplicate_windows >= 1);
  CHECK(events_with(rig, core::Reason::duplicate_id) >= 1);
}
