// SPDX-License-Identifier: Apache-2.0
// The bus loop against simulated motors, on simulated time: counts and
// states, never wall-clock timings.
#include <catch2/catch.hpp>

#include <cmath>

#include <limits>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

TEST_CASE("disabled motors are polled with stop at their rate and report feedback") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  static_cast<void>(rig.sniffed_requests());
  const auto sent_before = rig.snapshot().stats.frames_sent;
  rig.run(100 * kMs);
  // 50 slots per motor in 100 ms; the last frame may still be on the wire.
  const auto requests = rig.sniffed_requests();
  CHECK(requests.size() >= 99);
  CHECK(requests.size() <= 100);
  CHECK(rig::count_of<protocol::Stop>(requests) == requests.size());
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(rig.status(i).lifecycle == Lifecycle::disabled);
    CHECK(rig.status(i).missed_in_a_row <= 1);
  }
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  const auto& snapshot = rig.snapshot();
  CHECK(snapshot.count == 2);
  CHECK(snapshot.stats.frames_sent - sent_before == 100);
  CHECK(snapshot.stats.overruns == 0);
}

TEST_CASE("enable, then MIT setpoints move the motor to the target") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  const auto enabled = rig.simple(AdminOp::enable, 0);
  REQUIRE(enabled);
  CHECK(enabled->status == AdminStatus::ok);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.bus.motor(1)->enabled());
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(0).applied_sequence == 100);
  CHECK(rig.status(0).position == Approx(1.0).margin(0.02));
  CHECK(rig.status(1).lifecycle == Lifecycle::disabled);
}

TEST_CASE("a motor is never enabled before its configuration is applied, and never at start unless asked") {
  rig::Rig rig;
  CHECK(rig.loop->channel(0).request_enable() == core::EnableRefusal::not_configured);
  REQUIRE(rig.ready());
  rig.run(50 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("enable_on_start enables the motor once its configuration is verified") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.enable_on_start = true;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.bus.motor(1)->enabled());
}

TEST_CASE("setpoints are limited on the way to the motor, a NaN setpoint is dropped") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_max = 0.4F;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).position == Approx(0.4).margin(0.02));
  CHECK(rig.status(0).clamped_setpoints == 100);
  core::Setpoint bad = rig::mit(0.0F, 20.0F, 1.0F, 101);
  bad.torque = std::numeric_limits<float>::quiet_NaN();
  rig.setpoint(0, bad);
  rig.run(10 * kMs);
  CHECK(rig.status(0).rejected_setpoints == 1);
  CHECK(rig.status(0).applied_sequence == 100);
  CHECK(rig.status(0).position == Approx(0.4).margin(0.02));
}

TEST_CASE("the state says what the command frames asked for, after the limits, and nothing once stopped") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_min = -1.0F;
  hip.limits.position_max = 0.4F;
  hip.limits.velocity = 3.0F;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  CHECK(std::isnan(rig.status(0).sent_position));
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, 1));
  rig.run(10 * kMs);
  CHECK(rig.status(0).sent_position == Approx(0.4));  // the clamped target, not the asked one
  CHECK(rig.status(0).sent_velocity == Approx(0.0));
  CHECK(std::isnan(rig.status(0).sent_current));
  core::Setpoint spin = rig::mit(0.0F, 0.0F, 1.0F, 2);
  spin.velocity = 9.0F;
  rig.setpoint(0, spin);
  rig.run(10 * kMs);
  CHECK(std::isnan(rig.status(0).sent_position));  // kp 0: the position acts on nothing
  CHECK(rig.status(0).sent_velocity == Approx(3.0));
  for (std::uint64_t seq = 3; seq <= 20 && rig.status(0).mode != core::ControlMode::position; ++seq) {
    rig.setpoint(0, rig::position(-2.0F, seq));  // beyond the configured minimum of -1
    rig.run(10 * kMs);
  }
  rig.setpoint(0, rig::position(-2.0F, 21));
  rig.run(20 * kMs);
  CHECK(rig.status(0).mode == core::ControlMode::position);
  CHECK(rig.status(0).sent_position == Approx(hip.limits.position_min));  // loc_ref, clamped
  CHECK(std::isnan(rig.status(0).sent_velocity));
  REQUIRE(rig.simple(AdminOp::disable, 0)->status == AdminStatus::ok);
  rig.run(10 * kMs);
  CHECK(std::isnan(rig.status(0).sent_position));
  CHECK(std::isnan(rig.status(0).sent_velocity));
}

TEST_CASE("no fresh setpoint within the timeout: the motor damps, and a new setpoint resumes it") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.setpoint(0, rig::mit(0.5F, 20.0F, 1.0F, 1));
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  static_cast<void>(rig.sniffed_requests());  // forget the frames before the timeout
  rig.run(30 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  CHECK(rig.status(0).timeouts == 1);
  const auto requests = rig.sniffed_requests();
  const auto last = std::find_if(requests.rbegin(), requests.rend(), [](const protocol::Message& m) {
    return std::holds_alternative<protocol::MitCommand>(m);
  });
  REQUIRE(last != requests.rend());
  CHECK(std::get<protocol::MitCommand>(*last).kp == 0.0F);
  CHECK(std::get<protocol::MitCommand>(*last).kd == Approx(1.0).margin(0.01));
  rig.setpoint(0, rig::mit(0.5F, 20.0F, 1.0F, 2));
  rig.run(4 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  const auto timeout_event = std::find_if(rig.events.begin(), rig.events.end(), [](const core::BusMotorEvent& e) {
    return e.event.to == Lifecycle::timeout && e.event.reason == core::Reason::command_timeout;
  });
  CHECK(timeout_event != rig.events.end());
}

TEST_CASE("a latched timeout waits for an explicit clear") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.latch_timeout = true;
  hip.on_timeout = core::TimeoutAction::disable;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.setpoint(0, rig::mit(0.5F, 20.0F, 1.0F, 1));
  rig.run(40 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  rig.setpoint(0, rig::mit(0.5F, 20.0F, 1.0F, 2));
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  CHECK(rig.bus.motor(1)->enabled());
}

TEST_CASE("a motor silent for three slots and 50 ms goes offline and comes back by itself, disabled") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
  rig.bus.motor(2)->set_silent(true);
  rig.run(40 * kMs);
  CHECK(rig.status(1).lifecycle != Lifecycle::offline);  // a short silence is not offline yet
  CHECK(rig.status(1).missed_in_a_row >= 3);
  rig.run(20 * kMs);
  CHECK(rig.status(1).lifecycle == Lifecycle::offline);
  CHECK(rig.status(1).missed_replies >= 3);
  CHECK_FALSE(rig.status(1).configured);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  rig.bus.motor(2)->set_silent(false);
  REQUIRE(rig.ready());  // back, and configured again: it may have rebooted
  CHECK(rig.status(1).lifecycle == Lifecycle::disabled);
}

TEST_CASE("a fault latches until cleared, and the clear reaches the motor") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->inject_fault(sim::InjectedFault::encoder, t); });
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::fault);
  CHECK(rig.status(0).fault_word != 0);
  const auto refused = rig.simple(AdminOp::enable, 0);
  CHECK(refused->status == AdminStatus::rejected);
  CHECK(refused->detail == core::AdminDetail::motor_fault);
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::fault);
  CHECK(rig.simple(AdminOp::clear_fault, 0)->status == AdminStatus::ok);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK(rig.bus.motor(1)->fault_word() == 0);
}

TEST_CASE("e-stop stops every motor and holds until released") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  REQUIRE(rig.simple(AdminOp::enable, 1)->status == AdminStatus::ok);
  rig.loop->request_estop(true);
  rig.run(10 * kMs);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
  CHECK_FALSE(rig.bus.motor(2)->enabled());
  CHECK(rig.status(0).lifecycle == Lifecycle::estop);
  CHECK(rig.simple(AdminOp::enable, 0)->detail == core::AdminDetail::estop_active);
  rig.loop->request_estop(false);
  rig.run(kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("a motor that drops to reset by itself is reported disabled, not re-enabled") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  rig.bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->power_cycle(t); });
  rig.run(10 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}

TEST_CASE("bus-off and its recovery reach the monitor side as port events and in the snapshot") {
  rig::Rig rig;
  REQUIRE(rig.ready());
  rig.bus.post([](sim::SimBus& b, std::int64_t) { b.bus_off(20 * kMs); });
  rig.run(5 * kMs);
  CHECK(rig.snapshot().stats.bus_state == can::BusState::bus_off);
  rig.run(100 * kMs);
  std::vector<can::BusEventKind> kinds;
  can::BusEvent e;
  while (rig.outbox->take_port_event(e)) {
    kinds.push_back(e.kind);
  }
  CHECK(std::find(kinds.begin(), kinds.end(), can::BusEventKind::restarted) != kinds.end());
  CHECK(rig.snapshot().stats.bus_state == can::BusState::error_active);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);  // offline during the bus-off, back by itself
}

TEST_CASE("a reload's new limits and command timeout take effect on an enabled motor, without a restart") {
  auto hip = rig::motor("hip", 1, protocol::Model::rs00);
  hip.limits.position_max = 0.4F;
  rig::Rig rig({hip});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  std::uint64_t seq = 0;
  for (int i = 0; i < 50; ++i) {
    rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, ++seq));
    rig.run(10 * kMs);
  }
  REQUIRE(rig.status(0).position == Approx(0.4).margin(0.02));

  core::AdminRequest reload;
  reload.op = AdminOp::set_limits;
  reload.motor = 0;
  reload.limits = rig.loop->channel(0).settings().limits;
  reload.limits.position_max = 0.8F;
  reload.command_timeout_ms = 30;
  reload.on_timeout = core::TimeoutAction::hold;
  const auto applied = rig.request(reload);
  REQUIRE(applied);
  CHECK(applied->status == AdminStatus::ok);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  for (int i = 0; i < 100; ++i) {
    rig.setpoint(0, rig::mit(1.0F, 20.0F, 1.0F, ++seq));
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).position == Approx(0.8).margin(0.02));
  rig.run(40 * kMs);  // no setpoint for longer than the new 30 ms
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
}
