// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/config/sim_setup.hpp"
#include "robstride/protocol/codec.hpp"

using robstride::config::FaultAction;
using robstride::config::parse_sim_setup;

TEST_CASE("the shipped sim-motors.yaml loads") {
  const auto setup = robstride::config::load_sim_setup(ROBSTRIDE_SOURCE_DIR "/config/sim-motors.yaml");
  REQUIRE(setup.motors.size() == 2);
  CHECK(setup.motors[0].id == 1);
  CHECK(setup.motors[0].spec.model == robstride::protocol::Model::rs03);
  CHECK(setup.motors[1].spec.model == robstride::protocol::Model::rs00);
  CHECK(setup.bus.bitrate == 1'000'000);
}

TEST_CASE("motors, quirks, physics, ranges and scheduled faults are read") {
  const auto setup = parse_sim_setup(R"(
bitrate: 500000
seed: 7
wire_faults: {drop: 0.01, duplicate: 0.02}
motors:
  - id: 3
    model: RS06
    quirks: {save_replies_with_type0: true, reply_latency_us: 400}
    physics: {load_torque: -1.5, coulomb_friction: 0.2, hard_stops: [-1, 2.5]}
    ranges: {velocity: 20}
    wire_faults: {duplicate: 0.5}
    faults:
      - {at: 1.5, inject: over_temperature}
      - {at: 2, action: silent, duration: 0.5}
)",
                                     "test.yaml");
  CHECK(setup.bus.bitrate == 500'000);
  CHECK(setup.bus.seed == 7);
  CHECK(setup.wire.drop == 0.01);
  CHECK(setup.wire.duplicate == 0.02);
  REQUIRE(setup.motors.size() == 1);
  const auto& m = setup.motors[0];
  CHECK(m.quirks.save_replies_with_type0);
  CHECK(m.quirks.reply_latency_ns == 400'000);
  CHECK(m.physics.load_torque == -1.5);
  CHECK(m.physics.coulomb_friction == 0.2);
  CHECK(m.physics.hard_stop_min == -1.0);
  CHECK(m.physics.hard_stop_max == 2.5);
  CHECK(m.spec.ranges.velocity_max == 20.0F);
  CHECK(m.spec.ranges.torque_max == 36.0F);
  REQUIRE(setup.motor_wire.size() == 1);
  CHECK(setup.motor_wire[0].motor_id == 3);
  CHECK(setup.motor_wire[0].faults.duplicate == 0.5);
  REQUIRE(setup.faults.size() == 2);
  CHECK(setup.faults[0].motor_id == 3);
  CHECK(setup.faults[0].action == FaultAction::inject);
  CHECK(setup.faults[1].action == FaultAction::silent);
  CHECK(setup.faults[1].duration_s == 0.5);
}

TEST_CASE("a simulated motor speaks the protocol its configuration names, in the status layout it names") {
  const auto setup = parse_sim_setup(R"(
motors:
  - {id: 1, model: rs-02}
  - {id: 2, model: rs-02, protocol: mit}
  - {id: 3, model: rs-02, protocol: mit, mit_status_layout: temperature16}
)",
                                     "test.yaml");
  REQUIRE(setup.motors.size() == 3);
  CHECK(setup.motors[0].protocol == robstride::protocol::Protocol::private_can);
  CHECK(setup.motors[1].protocol == robstride::protocol::Protocol::mit);
  CHECK(setup.motors[1].mit_status_layout == robstride::protocol::mit::StatusLayout::flags_and_temperature12);
  CHECK(setup.motors[2].mit_status_layout == robstride::protocol::mit::StatusLayout::temperature16);
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00, protocol: canopen}\n", "m.yaml"),
                    Catch::Contains("motors[0].protocol") && Catch::Contains("private") && Catch::Contains("mit"));
}

TEST_CASE("mistakes name file, line, column and key, and say what was expected") {
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - id: 1\n    modle: rs-00\n", "m.yaml"),
                    Catch::Contains("m.yaml:3:5: motors[0].modle: unknown key"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-09}\n", "m.yaml"),
                    Catch::Contains("unknown model 'rs-09'") && Catch::Contains("rs-00, rs-01"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00}\n  - {id: 1, model: rs-03}\n", "m.yaml"),
                    Catch::Contains("motor id 1 is used twice"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 200, model: rs-00}\n", "m.yaml"),
                    Catch::Contains("outside 1..127"));
  CHECK_THROWS_WITH(parse_sim_setup("wire_faults: {drop: 2}\nmotors:\n  - {id: 1, model: rs-00}\n", "m.yaml"),
                    Catch::Contains("wire_faults.drop") && Catch::Contains("from 0 to 1"));
  CHECK_THROWS_WITH(parse_sim_setup("bitrate: 800000\nmotors:\n  - {id: 1, model: rs-00}\n", "m.yaml"),
                    Catch::Contains("bitrate"));
  CHECK_THROWS_WITH(parse_sim_setup("motors: []\n", "m.yaml"), Catch::Contains("at least one motor"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00, faults: [{at: 1, inject: melt}]}\n", "m.yaml"),
                    Catch::Contains("unknown fault 'melt'"));
  CHECK_THROWS_WITH(parse_sim_setup("motors: [\n", "m.yaml"), Catch::Contains("not valid YAML"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: one, model: rs-00}\n", "m.yaml"),
                    Catch::Contains("expected a motor id"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00, physics: {hard_stops: [1, 2]}}\n", "m.yaml"),
                    Catch::Contains("motors[0].physics.hard_stops") && Catch::Contains("MIN below 0"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00, physics: {hard_stops: 1}}\n", "m.yaml"),
                    Catch::Contains("expected [MIN, MAX] in rad"));
  CHECK_THROWS_WITH(parse_sim_setup("motors:\n  - {id: 1, model: rs-00, physics: {coulomb_friction: -1}}\n", "m.yaml"),
                    Catch::Contains("must not be negative"));
}

TEST_CASE("scheduled faults from the configuration fire at their times") {
  const auto setup = parse_sim_setup(R"(
motors:
  - id: 1
    model: rs-00
    quirks: {announce_at_boot: false}
    faults:
      - {at: 0.5, inject: uncalibrated}
      - {at: 1.0, action: silent, duration: 0.5}
)",
                                     "faults.yaml");
  robstride::ManualClock clock;
  robstride::sim::SimBus bus(setup.bus, clock);
  robstride::config::add_motors(bus, setup);
  auto port = bus.connect("host");
  robstride::config::schedule_faults(bus, setup.faults, 0);
  bus.run_until(400'000'000);
  CHECK(bus.motor(1)->fault_word() == 0);
  bus.run_until(600'000'000);
  CHECK(bus.motor(1)->fault_word() == (1U << 7));
  const auto ping = robstride::protocol::encode(robstride::protocol::GetDeviceId{0xFD, 1},
                                                robstride::protocol::manual_ranges(robstride::protocol::Model::rs00));
  std::array<robstride::can::ReceivedFrame, 8> got{};
  bus.run_until(1'100'000'000);
  port->receive(got);
  REQUIRE(port->send(ping.value()) == robstride::can::SendStatus::sent);
  bus.run_until(1'200'000'000);
  CHECK(port->receive(got) == 0);  // silent
  bus.run_until(1'600'000'000);
  REQUIRE(port->send(ping.value()) == robstride::can::SendStatus::sent);
  bus.run_until(1'700'000'000);
  CHECK(port->receive(got) == 1);  // speaking again
}
