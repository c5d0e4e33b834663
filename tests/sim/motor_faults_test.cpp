// SPDX-License-Identifier: Apache-2.0
// Faults: raised by physics or injection, seen in type-2 bits and type-21
// reports, latched until cleared.
#include <catch2/catch.hpp>

#include "robstride/protocol/faults.hpp"
#include "sim_harness.hpp"

using namespace sim_test;
using rp::Model;
namespace fb = rp::feedback_fault;

namespace {

void setup(Harness& h) {
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.send(rp::Enable{kHost, 1});
  h.run(2 * kMs);
}

}  // namespace

TEST_CASE("over-temperature latches, disables, reports type 21, and clears only once cool") {
  Harness h;
  setup(h);
  h.bus().motor(1)->set_temperature(150.0);
  const auto replies = h.replies(2 * kMs);
  REQUIRE(replies.size() == 1);
  const auto& report = std::get<rp::FaultReport>(replies[0]);
  CHECK(report.motor_id == 1);
  CHECK((report.faults & 1U) == 1U);
  CHECK(report.warnings == 1U);
  auto status = h.feedback(1);
  CHECK(status.mode == rp::MotorMode::reset);
  CHECK((status.faults & fb::over_temperature) != 0);

  h.send(rp::Enable{kHost, 1});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs)[0].mode == rp::MotorMode::reset);
  h.send(rp::ClearFault{kHost, 1});
  CHECK((h.replies_of<rp::Feedback>(2 * kMs)[0].faults & fb::over_temperature) != 0);

  h.bus().motor(1)->set_temperature(40.0);
  h.send(rp::ClearFault{kHost, 1});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs)[0].faults == 0);
  h.send(rp::Enable{kHost, 1});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs)[0].mode == rp::MotorMode::run);
}

TEST_CASE("holding full current long enough reaches over-temperature by physics alone") {
  Harness h;
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
  config.physics.thermal_capacity = 1.0;
  config.thresholds.stall_seconds = 1e9;  // isolate the thermal fault from the stall fault
  h.add(config);
  h.run(1 * kMs);
  h.write(1, "run_mode", 3);
  h.send(rp::Enable{kHost, 1});
  h.write(1, "iq_ref", 16.0);
  h.bus().motor(1)->set_load_torque(-14.0);
  const auto reports = h.replies_of<rp::FaultReport>(3000 * kMs);
  REQUIRE(reports.size() == 1);
  CHECK((reports[0].faults & 1U) == 1U);
  CHECK_FALSE(h.bus().motor(1)->enabled());
}

TEST_CASE("under-voltage latches while the supply is low") {
  Harness h;
  setup(h);
  h.bus().motor(1)->set_bus_voltage(10.0);
  CHECK(h.replies_of<rp::FaultReport>(2 * kMs).size() == 1);
  CHECK((h.feedback(1).faults & fb::under_voltage) != 0);
  h.send(rp::ClearFault{kHost, 1});
  CHECK((h.replies_of<rp::Feedback>(2 * kMs)[0].faults & fb::under_voltage) != 0);
  h.bus().motor(1)->set_bus_voltage(48.0);
  h.send(rp::ClearFault{kHost, 1});
  CHECK(h.replies_of<rp::Feedback>(2 * kMs)[0].faults == 0);
}

TEST_CASE("a stalled rotor at saturated torque raises the stall fault") {
  Harness h;
  setup(h);
  h.bus().motor(1)->set_load_torque(-14.0);
  h.send(rp::MitCommand{1, 0.0F, 0.0F, 0.0F, 0.0F, 14.0F});
  h.run(2500 * kMs);
  CHECK((h.bus().motor(1)->fault_word() & (1U << 14)) != 0);
  CHECK((h.feedback(1).faults & fb::stall) != 0);
}

TEST_CASE("injected faults show in both the type-2 bits and the type-21 word") {
  const std::array<std::pair<rs::InjectedFault, std::uint8_t>, 4> cases{{
      {rs::InjectedFault::encoder, fb::encoder},
      {rs::InjectedFault::uncalibrated, fb::uncalibrated},
      {rs::InjectedFault::over_current, fb::over_current},
      {rs::InjectedFault::stall, fb::stall},
  }};
  for (const auto& [fault, bit] : cases) {
    Harness h;
    setup(h);
    h.bus().motor(1)->inject_fault(fault, h.bus().now_ns());
    const auto reports = h.replies_of<rp::FaultReport>(2 * kMs);
    REQUIRE(reports.size() == 1);
    CHECK(reports[0].faults != 0);
    const auto status = h.feedback(1);
    CHECK(status.faults == bit);
    CHECK(status.mode == rp::MotorMode::reset);
    h.send(rp::ClearFault{kHost, 1});
    CHECK(h.replies_of<rp::Feedback>(2 * kMs)[0].faults == 0);
  }
}

TEST_CASE("a silent motor answers nothing until it speaks again") {
  Harness h;
  setup(h);
  h.bus().motor(1)->set_silent(true);
  h.send(rp::GetDeviceId{kHost, 1});
  CHECK(h.replies(5 * kMs).empty());
  h.bus().motor(1)->set_silent(false);
  h.send(rp::GetDeviceId{kHost, 1});
  CHECK(h.replies_of<rp::DeviceIdReply>(2 * kMs).size() == 1);
}

TEST_CASE("iq_test = 1 makes the next boot a calibration: mode calibration, no enable, and it fails under a load") {
  for (const double load : {0.0, 0.5}) {
    CAPTURE(load);
    Harness h;
    h.add(Model::rs00, 1);
    h.run(1 * kMs);
    h.bus().motor(1)->set_load_torque(load);
    h.send(rp::ParamWrite{kHost, 1, rp::param_index::iq_test, rp::pack_param_value(rp::ParamType::u8, 1).value()});
    h.send(rp::Save{kHost, 1});
    h.run(2 * kMs);
    h.bus().motor(1)->power_cycle(h.bus().now_ns());
    h.run(1 * kMs);
    CHECK(h.feedback(1).mode == rp::MotorMode::calibration);
    h.send(rp::Enable{kHost, 1});
    CHECK(h.replies_of<rp::Feedback>(2 * kMs).at(0).mode == rp::MotorMode::calibration);  // refused meanwhile
    h.send(rp::Stop{kHost, 1});
    CHECK(h.replies_of<rp::Feedback>(2 * kMs).at(0).mode == rp::MotorMode::calibration);  // a stop does not end it
    h.run(rs::Motor::kBootCalibrationNs);
    const auto after = h.feedback(1);
    CHECK(after.mode == rp::MotorMode::reset);
    if (load == 0.0) {
      CHECK(after.faults == 0);
      h.send(rp::Enable{kHost, 1});
      CHECK(h.replies_of<rp::Feedback>(2 * kMs).at(0).mode == rp::MotorMode::run);
    } else {
      CHECK(after.faults == fb::uncalibrated);  // the encoder calibration needs a free rotor
    }
  }
}

TEST_CASE("a boot without iq_test runs no calibration") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.bus().motor(1)->power_cycle(h.bus().now_ns());
  h.run(1 * kMs);
  CHECK(h.feedback(1).mode == rp::MotorMode::reset);
}
