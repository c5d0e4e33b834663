// SPDX-License-Identifier: Apache-2.0
// Firmware mode switches (stop → write run_mode → read back → enable) and the
// position, velocity and current modes, against simulated motors whose
// firmware drops run_mode writes while enabled (the simulator's default).
#include <catch2/catch.hpp>

#include "sim_rig.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using rig::kMs;

namespace {

constexpr std::uint16_t kRunMode = 0x7005;

bool is_write(const protocol::Message& m, std::uint16_t index) {
  const auto* w = std::get_if<protocol::ParamWrite>(&m);
  return w != nullptr && w->index == index;
}

bool is_read(const protocol::Message& m, std::uint16_t index) {
  const auto* r = std::get_if<protocol::ParamRead>(&m);
  return r != nullptr && r->index == index;
}

float written_float(const protocol::Message& m) {
  return static_cast<float>(
      protocol::unpack_param_value(protocol::ParamType::f32, std::get<protocol::ParamWrite>(m).value));
}

// Runs `ms` milliseconds; after each stop the daemon sends, the sniffer
// (standing in for firmware that re-enables itself) sends an enable, up to
// `injections` times: the following run_mode write lands on an enabled motor.
std::vector<protocol::Message> run_reenabling(rig::Rig& rig, int ms, int injections) {
  std::vector<protocol::Message> seen;
  for (int i = 0; i < ms * 20; ++i) {
    rig.run(50'000);
    for (const auto& m : rig.sniffed_requests()) {
      seen.push_back(m);
      if (std::holds_alternative<protocol::Stop>(m) && injections > 0) {
        --injections;
        rig.sniffer->send(protocol::encode(protocol::Enable{0xFD, 1}, {}).value());
      }
    }
  }
  return seen;
}

}  // namespace

TEST_CASE("a velocity setpoint to an enabled MIT motor switches it through stop, write, read back, enable") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  static_cast<void>(rig.sniffed_requests());
  for (std::uint64_t seq = 1; seq <= 50; ++seq) {
    rig.setpoint(0, rig::velocity(2.0F, seq));
    rig.run(10 * kMs);
  }
  const auto sent = rig.sniffed_requests();
  // The first frames after the setpoint: the switch, then the velocity-mode priming, then enable.
  REQUIRE(sent.size() > 8);
  CHECK(std::holds_alternative<protocol::Stop>(sent[0]));
  CHECK(is_write(sent[1], kRunMode));
  CHECK(std::get<protocol::ParamWrite>(sent[1]).value[0] == 2);
  CHECK(is_read(sent[2], kRunMode));
  CHECK(is_write(sent[3], 0x7028));  // canTimeout, re-asserted on every enable
  CHECK(is_write(sent[4], 0x7018));  // limit_cur
  CHECK(is_write(sent[5], 0x700B));  // limit_torque
  CHECK(is_write(sent[6], 0x700A));  // spd_ref = 0 before enabling
  CHECK(written_float(sent[6]) == 0.0F);
  CHECK(std::holds_alternative<protocol::Enable>(sent[7]));
  CHECK(rig::count_of<protocol::MitCommand>(sent) == 0);
  CHECK(rig.status(0).lifecycle == Lifecycle::enabled);
  CHECK(rig.status(0).run_mode == core::run_mode::velocity);
  CHECK(rig.status(0).mode_switches == 1);
  CHECK(rig.bus.motor(1)->parameters().get(kRunMode) == 2);
  CHECK(rig.status(0).velocity == Approx(2.0).margin(0.1));
}

TEST_CASE("a run_mode write the firmware ignores while enabled is retried from stop") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  static_cast<void>(rig.sniffed_requests());
  rig.setpoint(0, rig::velocity(1.0F, 1));
  const auto sent = run_reenabling(rig, 40, 1);
  CHECK(std::count_if(sent.begin(), sent.end(), [](const auto& m) { return is_write(m, kRunMode); }) == 2);
  CHECK(rig.status(0).run_mode == core::run_mode::velocity);
  CHECK(rig.status(0).mode_switches == 1);
  CHECK(rig.bus.motor(1)->enabled());  // enabled again after the switch
}

TEST_CASE("a switch that never reads back leaves the motor disabled and reports it") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  static_cast<void>(rig.sniffed_requests());
  rig.setpoint(0, rig::velocity(1.0F, 1));
  const auto sent = run_reenabling(rig, 60, 100);
  CHECK(std::count_if(sent.begin(), sent.end(), [](const auto& m) { return is_write(m, kRunMode); }) ==
        core::MotorChannel::kModeSwitchAttempts);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK(rig.status(0).run_mode == core::run_mode::operation_control);
  const auto failed = std::find_if(rig.events.begin(), rig.events.end(), [](const core::BusMotorEvent& e) {
    return e.event.reason == core::Reason::mode_switch_failed;
  });
  REQUIRE(failed != rig.events.end());
  CHECK(failed->event.run_mode_read == 0);
}

TEST_CASE("a position (CSP) motor enables where it stands, tracks loc_ref, and holds on timeout") {
  auto wrist = rig::motor("wrist", 1, protocol::Model::rs00);
  wrist.mode = core::ControlMode::position;
  wrist.limits.velocity = 3.0F;
  rig::Rig rig({wrist});
  REQUIRE(rig.ready());
  CHECK(rig.status(0).run_mode == core::run_mode::csp);
  CHECK(rig.bus.motor(1)->parameters().get(kRunMode) == 5);
  static_cast<void>(rig.sniffed_requests());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  const auto priming = rig.sniffed_requests();
  REQUIRE(priming.size() >= 5);
  CHECK(is_write(priming[0], 0x7028));  // canTimeout, re-asserted on every enable
  CHECK(is_write(priming[1], 0x7017));  // limit_spd from the configured velocity limit
  CHECK(written_float(priming[1]) == 3.0F);
  CHECK(is_write(priming[2], 0x700B));  // limit_torque from the configured torque limit
  CHECK(is_write(priming[3], 0x7016));  // loc_ref = where it stands
  CHECK(written_float(priming[3]) == Approx(rig.status(0).position).margin(0.01));
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    core::Setpoint s;
    s.mode = core::ControlMode::position;
    s.position = 1.5F;
    s.sequence = seq;
    rig.setpoint(0, s);
    rig.run(10 * kMs);
  }
  CHECK(rig.status(0).position == Approx(1.5).margin(0.05));
  CHECK(rig.status(0).mode_switches == 0);
  rig.run(100 * kMs);  // no setpoints: the watchdog holds the position
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  CHECK(rig.status(0).position == Approx(1.5).margin(0.05));
  CHECK(rig.bus.motor(1)->enabled());
}

TEST_CASE("a current motor streams iq_ref, and a timeout sets it to zero") {
  auto gripper = rig::motor("gripper", 1, protocol::Model::rs00, 100);
  gripper.mode = core::ControlMode::current;
  gripper.command_timeout_ms = 50;
  rig::Rig rig({gripper});
  REQUIRE(rig.ready());
  REQUIRE(rig.simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  core::Setpoint s;
  s.mode = core::ControlMode::current;
  s.current = 1.0F;
  s.sequence = 1;
  rig.setpoint(0, s);
  rig.run(20 * kMs);
  CHECK(rig.bus.motor(1)->parameters().get(0x7006) == Approx(1.0));
  rig.run(100 * kMs);
  CHECK(rig.status(0).lifecycle == Lifecycle::timeout);
  CHECK(rig.bus.motor(1)->parameters().get(0x7006) == 0.0);
}

TEST_CASE("set-mode on a disabled motor switches the firmware mode without enabling it") {
  rig::Rig rig({rig::motor("hip", 1, protocol::Model::rs00)});
  REQUIRE(rig.ready());
  core::AdminRequest r;
  r.op = AdminOp::set_mode;
  r.mode = core::ControlMode::current;
  const auto result = rig.request(r);
  REQUIRE(result);
  CHECK(result->status == AdminStatus::ok);
  CHECK(rig.status(0).run_mode == core::run_mode::current);
  CHECK(rig.status(0).lifecycle == Lifecycle::disabled);
  CHECK_FALSE(rig.bus.motor(1)->enabled());
}
