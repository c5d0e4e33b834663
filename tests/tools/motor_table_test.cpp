// SPDX-License-Identifier: Apache-2.0
// The status and watch table: what a tired operator reads first.
#include <catch2/catch.hpp>

#include <sstream>

#include "motor_table.hpp"

namespace core = robstride::core;
using robstridectl::BusView;
using robstridectl::EventView;
using robstridectl::MotorView;

namespace {

MotorView hip(bool configured, core::Lifecycle state) {
  MotorView m;
  m.bus = "leg";
  m.name = "hip";
  m.id = 1;
  m.model = "rs-03";
  m.mode = core::ControlMode::position;
  m.lifecycle = state;
  m.configured = configured;
  m.feedback_age_ns = 2'000'000;
  return m;
}

std::string table(const MotorView& m, const robstridectl::SetupFailures& failures = {}) {
  std::ostringstream out;
  robstridectl::print_motor_table({BusView{"leg", 1, 0, {m}}}, {}, failures, false, out);
  return out.str();
}

}  // namespace

TEST_CASE("a motor whose set-up never completed reads 'not configured', not 'disabled', and says why") {
  const std::string plain = table(hip(false, core::Lifecycle::disabled));
  CHECK(plain.find("disabled") == std::string::npos);
  CHECK(plain.find("not configured") != std::string::npos);
  CHECK(plain.find("hip: not configured: ") != std::string::npos);
  CHECK(plain.find("enable and setpoints are refused") != std::string::npos);
  CHECK(plain.find("robstridectl events hip") != std::string::npos);

  robstridectl::SetupFailures failures;
  failures.take(
      EventView{"leg", "hip", "setup_failed", "configure hip: timeout: no answer; trying again in 500 ms", 0});
  failures.take(EventView{"leg", "knee", "setup_failed", "configure knee: something else", 0});
  failures.take(EventView{"leg", "hip", "offline", "hip: offline", 0});
  const std::string told = table(hip(false, core::Lifecycle::disabled), failures);
  CHECK(told.find("last attempt: configure hip: timeout: no answer; trying again in 500 ms") != std::string::npos);
  CHECK(told.find("knee") == std::string::npos);
}

TEST_CASE("a configured motor and an offline one show their state and no set-up line") {
  const std::string configured = table(hip(true, core::Lifecycle::disabled));
  CHECK(configured.find("disabled") != std::string::npos);
  CHECK(configured.find("not configured") == std::string::npos);
  const std::string offline = table(hip(false, core::Lifecycle::offline));
  CHECK(offline.find("offline") != std::string::npos);
  CHECK(offline.find("not configured") == std::string::npos);
}

TEST_CASE("a fault both the feedback bits and the fault word report is one name in the table") {
  MotorView m = hip(true, core::Lifecycle::fault);
  m.fault_bits = 0x04;   // over_temperature in the feedback's bits
  m.fault_word = 0x01U;  // and in the fault word
  const std::string text = table(m);
  CHECK(text.find("over_temperature") != std::string::npos);
  CHECK(text.find("over_temperature, over_temperature") == std::string::npos);
}
