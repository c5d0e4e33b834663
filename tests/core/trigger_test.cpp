// SPDX-License-Identifier: Apache-2.0
// Setpoint-triggered motors and grouped schedules, on simulated time: what goes on the wire
// and when, counted per motor.
#include <poll.h>

#include <catch2/catch.hpp>

#include <map>
#include <variant>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::Lifecycle;
using rig::kMs;

namespace {

constexpr std::int64_t kStepNs = 50'000;

core::MotorSettings triggered(std::string name, std::uint8_t id, double rate_hz, double min_rate_hz) {
  core::MotorSettings m = rig::motor(std::move(name), id, protocol::Model::rs00, rate_hz);
  m.trigger = core::Trigger::setpoint;
  m.min_rate_hz = min_rate_hz;
  m.command_timeout_ms = 200;
  return m;
}

// Frames the daemon sent since the last call, per motor id.
std::map<std::uint8_t, int> frames_per_motor(const rig::Rig& r) {
  std::map<std::uint8_t, int> out;
  for (const auto& m : r.sniffed_requests()) {
    ++out[std::visit([](const auto& message) { return message.motor_id; }, m)];
  }
  return out;
}

bool woken(const core::BusLoop& loop) {
  pollfd fd{loop.wake_signal().fd(), POLLIN, 0};
  return ::poll(&fd, 1, 0) == 1;
}

}  // namespace

TEST_CASE("trigger setpoint: a fresh setpoint goes out in the step that finds it, not at the motor's slot") {
  rig::Rig r({triggered("hip", 1, 500, 20)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.run(100 * kMs);  // past the enable sequence: the clock polls every 50 ms now
  static_cast<void>(r.sniffed_requests());
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    r.run(3 * kMs);  // further apart than 1 / rate_hz: each may go at once
    static_cast<void>(r.sniffed_requests());
    r.step();
    CHECK_FALSE(woken(*r.loop));
    r.setpoint(0, rig::mit(0.2F, 5.0F, 0.5F, seq));
    CHECK(woken(*r.loop));  // the inbox wakes the bus thread for a triggered motor
    r.now += kStepNs;
    r.step();
    r.bus.run_until(r.now + 1 * kMs);  // the frame's time on the wire; the loop does not step meanwhile
    const auto sent = r.sniffed_requests();
    r.now += 1 * kMs;
    REQUIRE(rig::count_of<protocol::MitCommand>(sent) == 1);
    CHECK(r.status(0).applied_sequence == seq);
  }
  CHECK(r.status(0).lifecycle == Lifecycle::enabled);
}

TEST_CASE("trigger setpoint: a flood of setpoints never sends more than rate_hz, and each frame is answered") {
  rig::Rig r({triggered("hip", 1, 500, 20), rig::motor("knee", 2, protocol::Model::rs03, 500)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.run(100 * kMs);
  static_cast<void>(r.sniffed_requests());
  const std::uint64_t replies_before = r.status(0).replies;
  std::uint64_t seq = 0;
  std::map<std::uint8_t, int> frames;
  for (std::int64_t t = 0; t < 1'000 * kMs; t += kStepNs) {  // a setpoint every 50 µs for 1 s: 20 kHz
    r.setpoint(0, rig::mit(0.1F, 5.0F, 0.5F, ++seq));
    r.run(kStepNs);
    for (const auto& [id, n] : frames_per_motor(r)) {
      frames[id] += n;
    }
  }
  CHECK(frames.at(1) <= 501);
  CHECK(frames.at(1) >= 490);  // it does go as fast as it may
  CHECK(frames.at(2) == 500);  // the clock motor beside it keeps its slots
  CHECK(r.status(0).replies - replies_before >= 489);
  CHECK(r.snapshot().stats.overruns == 0);
}

TEST_CASE("trigger setpoint: without setpoints the clock polls at min_rate_hz and the watchdog still acts") {
  rig::Rig r({triggered("hip", 1, 500, 20)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.setpoint(0, rig::mit(0.1F, 5.0F, 0.5F, 1));
  r.run(100 * kMs);
  static_cast<void>(r.sniffed_requests());
  r.run(1'000 * kMs);
  const int polls = frames_per_motor(r).at(1);
  CHECK(polls >= 19);
  CHECK(polls <= 21);
  // The last setpoint is 1.1 s old against a 200 ms watchdog.
  CHECK(r.status(0).lifecycle == Lifecycle::timeout);
  CHECK(r.status(0).missed_replies == 0);
}

TEST_CASE("a clock motor's setpoint waits for its slot and does not wake the bus thread") {
  rig::Rig r({rig::motor("hip", 1, protocol::Model::rs00, 100)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.run(100 * kMs);
  r.step();
  r.setpoint(0, rig::mit(0.1F, 5.0F, 0.5F, 1));
  CHECK_FALSE(woken(*r.loop));
}

TEST_CASE("grouped: every motor due in a tick goes back to back, and each keeps its rate") {
  rig::Rig r({rig::motor("a", 1, protocol::Model::rs00, 1000), rig::motor("b", 2, protocol::Model::rs00, 500),
              rig::motor("c", 3, protocol::Model::rs00, 500), rig::motor("d", 4, protocol::Model::rs00, 250)});
  r.settings.schedule = core::SchedulePlan::grouped;
  r.restart_loop();
  REQUIRE(r.ready());
  static_cast<void>(r.sniffed_requests());
  int ticks_with_frames = 0;
  std::map<std::uint8_t, int> frames;
  for (std::int64_t t = 0; t < 1'000 * kMs; t += kStepNs) {
    const std::uint64_t sent_before = r.loop->stats().frames_sent;
    r.run(kStepNs);
    ticks_with_frames += r.loop->stats().frames_sent != sent_before ? 1 : 0;
    for (const auto& [id, n] : frames_per_motor(r)) {
      frames[id] += n;
    }
  }
  CHECK(frames[1] == 1000);
  CHECK(frames[2] == 500);
  CHECK(frames[3] == 500);
  CHECK(frames[4] == 250);
  // Spread, 2250 frames would take 2250 ticks; grouped, they share the 1000 ticks of the fastest.
  CHECK(ticks_with_frames == 1000);
  CHECK(r.snapshot().stats.overruns == 0);
}

TEST_CASE("spread: motors of equal rate never share a tick") {
  rig::Rig r({rig::motor("a", 1, protocol::Model::rs00, 500), rig::motor("b", 2, protocol::Model::rs00, 500)});
  REQUIRE(r.ready());
  static_cast<void>(r.sniffed_requests());
  int shared = 0;
  for (std::int64_t t = 0; t < 200 * kMs; t += kStepNs) {
    const std::uint64_t sent_before = r.loop->stats().frames_sent;
    r.run(kStepNs);
    shared += r.loop->stats().frames_sent - sent_before > 1 ? 1 : 0;
  }
  CHECK(shared == 0);
}

TEST_CASE("a bus loop hands out one inbox and one outbox") {
  rig::Rig r;
  CHECK_THROWS_WITH(r.loop->take_inbox(), Catch::Contains("already taken"));
  CHECK_THROWS_WITH(r.loop->take_outbox(), Catch::Contains("already taken"));
}

TEST_CASE("trigger setpoint: a setpoint whose frame went to a read-back goes out at the next free moment") {
  rig::Rig r({triggered("hip", 1, 500, 20)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.run(100 * kMs);
  static_cast<void>(r.sniffed_requests());
  int read_backs = 0;
  for (std::uint64_t seq = 1; seq <= 400; ++seq) {  // 1.2 s: the guarded parameters are read back every 400 ms
    r.setpoint(0, rig::mit(0.05F * static_cast<float>(seq % 10), 5.0F, 0.5F, seq));
    r.run(3 * kMs);  // 1.5 periods at rate_hz: room for the read-back and the command after it
    const auto sent = r.sniffed_requests();
    read_backs += static_cast<int>(rig::count_of<protocol::ParamRead>(sent));
    INFO("setpoint " << seq);
    REQUIRE(rig::count_of<protocol::MitCommand>(sent) >= 1);
  }
  CHECK(read_backs >= 2);  // the case this is about did happen
}

TEST_CASE("trigger setpoint: a flood of setpoints wakes the bus thread once per frame, not once per setpoint") {
  rig::Rig r({triggered("hip", 1, 500, 20)});
  REQUIRE(r.ready());
  REQUIRE(r.simple(AdminOp::enable, 0)->status == core::AdminStatus::ok);
  r.run(100 * kMs);
  r.setpoint(0, rig::mit(0.1F, 5.0F, 0.5F, 1));
  for (int i = 0; i < 100 && r.status(0).applied_sequence != 1; ++i) {
    r.run(kStepNs);
  }
  REQUIRE(r.status(0).applied_sequence == 1);  // just sent: the next may go 2 ms later
  r.setpoint(0, rig::mit(0.2F, 5.0F, 0.5F, 2));
  CHECK(woken(*r.loop));  // the mailbox was empty: announced
  r.now += kStepNs;
  r.step();  // too early to send; the signal lowered, it waits for the max rate
  CHECK_FALSE(woken(*r.loop));
  for (std::uint64_t seq = 3; seq <= 100; ++seq) {
    r.setpoint(0, rig::mit(0.3F, 5.0F, 0.5F, seq));
    CHECK_FALSE(woken(*r.loop));  // already announced: no wake-up per setpoint
  }
  r.run(3 * kMs);
  CHECK(r.status(0).applied_sequence == 100);  // the newest one went out at the next free moment
}
