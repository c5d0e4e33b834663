// SPDX-License-Identifier: Apache-2.0
// The e-stop is an event, not a level: an e-stop and its release that reach the
// bus loop between two steps still stop every motor, whatever state it was in.
#include <catch2/catch.hpp>

#include <string>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

core::Setpoint moving_mit(std::uint64_t sequence) {
  core::Setpoint s = rig::mit(0, 0, 1, sequence);
  s.velocity = 2;  // drives the joint at 2 rad/s through kd alone
  return s;
}

// Runs `ms` milliseconds, posting a fresh moving setpoint to the hip every millisecond.
void stream(rig::Rig& rig, int ms, std::uint64_t& sequence) {
  for (int i = 0; i < ms; ++i) {
    rig.setpoint(0, moving_mit(++sequence));
    rig.run(kMs);
  }
}

// Brings the hip into `state`; the knee stays disabled.
void bring_to(rig::Rig& rig, Lifecycle state, std::uint64_t& sequence) {
  switch (state) {
    case Lifecycle::disabled:
      break;
    case Lifecycle::enabled:
      REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
      stream(rig, 50, sequence);
      REQUIRE(rig.bus.motor(1)->physics().velocity > 1.0);
      break;
    case Lifecycle::timeout:
      REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
      stream(rig, 10, sequence);
      rig.run(40 * kMs);
      break;
    case Lifecycle::enabling: {
      core::AdminRequest enable;
      enable.op = AdminOp::enable;
      enable.motor = 0;
      enable.tag = 9000;
      REQUIRE(rig.inbox->submit(enable));
      for (int i = 0; i < 100 && rig.status(0).lifecycle != Lifecycle::enabling; ++i) {
        rig.run(50'000);
      }
      break;
    }
    case Lifecycle::switching:
      rig.setpoint(0, rig::velocity(0, ++sequence));  // another firmware mode: the channel switches first
      REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
      rig.setpoint(0, rig::mit(0, 0, 1, ++sequence));
      for (int i = 0; i < 100 && rig.status(0).lifecycle != Lifecycle::switching; ++i) {
        rig.run(50'000);
      }
      break;
    case Lifecycle::fault:
      REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
      rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->inject_fault(sim::InjectedFault::encoder, t); });
      rig.run(10 * kMs);
      break;
    case Lifecycle::offline:
      REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
      rig.bus.motor(1)->set_silent(true);
      stream(rig, 100, sequence);
      break;
    case Lifecycle::estop:
      rig.loop->request_estop(true);
      rig.run(kMs);
      break;
  }
  REQUIRE(rig.status(0).lifecycle == state);
}

std::size_t estop_events(const rig::Rig& rig, std::size_t motor, std::size_t from) {
  std::size_t n = 0;
  for (std::size_t k = from; k < rig.events.size(); ++k) {
    const auto& e = rig.events[k];
    n += e.motor == motor && e.event.to == Lifecycle::estop && e.event.reason == core::Reason::estop ? 1U : 0U;
  }
  return n;
}

}  // namespace

TEST_CASE("an e-stop and its release between two steps stop every motor, from every state") {
  const auto state = GENERATE(Lifecycle::disabled, Lifecycle::enabling, Lifecycle::enabled, Lifecycle::switching,
                              Lifecycle::fault, Lifecycle::timeout, Lifecycle::offline);
  CAPTURE(std::string(core::lifecycle_name(state)));
  rig::Rig rig;
  REQUIRE(rig.ready());
  std::uint64_t sequence = 0;
  bring_to(rig, state, sequence);
  const std::size_t events_before = rig.events.size();

  rig.inbox->request_estop(true);
  rig.inbox->request_estop(false);
  stream(rig, 1, sequence);

  for (std::size_t m = 0; m < 2; ++m) {
    CHECK(estop_events(rig, m, events_before) == 1);
  }
  CHECK(rig.status(0).lifecycle != Lifecycle::estop);  // the release came after it, and was applied
  CHECK_FALSE(core::is_enabled_state(rig.status(0).lifecycle));
  rig.bus.motor(1)->set_silent(false);
  stream(rig, 100, sequence);  // a client that keeps streaming does not bring it back
  CHECK_FALSE(core::is_enabled_state(rig.status(0).lifecycle));
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("a release that reaches the loop before its e-stop leaves the e-stop in force") {
  const auto state = GENERATE(Lifecycle::disabled, Lifecycle::enabled, Lifecycle::estop);
  CAPTURE(std::string(core::lifecycle_name(state)));
  rig::Rig rig;
  REQUIRE(rig.ready());
  std::uint64_t sequence = 0;
  bring_to(rig, state, sequence);

  rig.inbox->request_estop(false);
  rig.inbox->request_estop(true);
  stream(rig, 20, sequence);

  CHECK(rig.status(0).lifecycle == Lifecycle::estop);
  CHECK(rig.status(1).lifecycle == Lifecycle::estop);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  CHECK(rig.simple(AdminOp::enable, 0)->detail == core::AdminDetail::estop_active);
}

TEST_CASE("every e-stop of a burst is applied: twenty stop-and-release pairs, twenty stops") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  std::uint64_t sequence = 0;
  for (int pair = 0; pair < 20; ++pair) {
    REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
    stream(rig, 20, sequence);
    REQUIRE(rig.bus.motor(1)->enabled());
    const std::size_t events_before = rig.events.size();
    rig.inbox->request_estop(true);
    rig.inbox->request_estop(false);
    stream(rig, 20, sequence);
    CHECK(estop_events(rig, 0, events_before) == 1);
    CHECK_FALSE(rig.bus.motor(1)->enabled());
  }
}

TEST_CASE("the stop at shutdown cannot be released by a client") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.loop->estop_for_shutdown();
  rig.inbox->request_estop(false);
  rig.run(5 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::estop);
  CHECK(rig.simple(AdminOp::enable, 0)->detail == core::AdminDetail::estop_active);
}

namespace {

// The hip enabled and moving, then e-stopped, then silent for 100 ms (long enough to go offline).
void silence_under_estop(rig::Rig& rig, std::uint64_t& sequence) {
  bring_to(rig, Lifecycle::enabled, sequence);
  rig.inbox->request_estop(true);
  stream(rig, 5, sequence);
  REQUIRE(rig.status(0).lifecycle == Lifecycle::estop);
  rig.bus.motor(1)->set_silent(true);
  stream(rig, 100, sequence);
}

}  // namespace

TEST_CASE("a motor that goes offline and comes back during an e-stop stays stopped through the release") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  std::uint64_t sequence = 0;
  silence_under_estop(rig, sequence);
  CHECK(rig.status(0).lifecycle == Lifecycle::offline);  // the operator sees it is gone
  rig.bus.motor(1)->set_silent(false);
  stream(rig, 20, sequence);
  CHECK(rig.status(0).lifecycle == Lifecycle::estop);  // back, and still under the e-stop

  core::AdminRequest enable;
  enable.op = AdminOp::enable;
  enable.motor = 0;
  const auto refused = rig.request(enable);
  REQUIRE(refused);
  CHECK(refused->detail == core::AdminDetail::estop_active);

  rig.inbox->request_estop(false);
  stream(rig, 100, sequence);
  CHECK_FALSE(core::is_enabled_state(rig.status(0).lifecycle));
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("a second e-stop on a motor gone silent under the first leaves it offline, with no event") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  std::uint64_t sequence = 0;
  silence_under_estop(rig, sequence);
  REQUIRE(rig.status(0).lifecycle == Lifecycle::offline);
  rig.collect();
  const std::size_t events_before = rig.events.size();

  rig.inbox->request_estop(true);  // an operator presses it again
  stream(rig, 100, sequence);
  rig.collect();
  CHECK(rig.status(0).lifecycle == Lifecycle::offline);
  std::size_t hip_changes = 0;
  for (std::size_t i = events_before; i < rig.events.size(); ++i) {
    hip_changes += rig.events[i].motor == 0 && rig.events[i].event.from != rig.events[i].event.to ? 1U : 0U;
  }
  CHECK(hip_changes == 0);  // not offline -> estop -> offline every time it is pressed

  rig.bus.motor(1)->set_silent(false);
  stream(rig, 20, sequence);
  CHECK(rig.status(0).lifecycle == Lifecycle::estop);  // back, and still under the e-stop
  rig.inbox->request_estop(false);
  stream(rig, 100, sequence);
  CHECK_FALSE(core::is_enabled_state(rig.status(0).lifecycle));
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}
