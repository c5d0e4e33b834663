// SPDX-License-Identifier: Apache-2.0
// The JSON forms robstridectl --json and robstride-web both send.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "robstride/client/json.hpp"
#include "robstride/client/views.hpp"

namespace client = robstride::client;
namespace core = robstride::core;
using nlohmann::json;

namespace {

client::MotorView shoulder() {
  client::MotorView m;
  m.bus = "left";
  m.name = "shoulder";
  m.id = 3;
  m.model = "rs-03";
  m.mode = core::ControlMode::position;
  m.lifecycle = core::Lifecycle::enabled;
  m.position = 0.25;
  m.feedback_age_ns = 1'500'000;
  return m;
}

}  // namespace

TEST_CASE("a motor's JSON names its mode and state, and its age in milliseconds") {
  const json j = client::motor_json(shoulder());
  CHECK(j["bus"] == "left");
  CHECK(j["name"] == "shoulder");
  CHECK(j["mode"] == "position");
  CHECK(j["state"] == "enabled");
  CHECK(j["position"] == 0.25);
  CHECK(j["feedback_age_ms"] == 1.5);
  CHECK(j["faults"] == json::array());
  CHECK(j["warnings"] == json::array());
}

TEST_CASE("a motor never heard has a null age, and a mode or state this client does not know is '?'") {
  client::MotorView m = shoulder();
  m.feedback_age_ns = -1;
  m.mode.reset();
  m.lifecycle.reset();
  const json j = client::motor_json(m);
  CHECK(j["feedback_age_ms"].is_null());
  CHECK(j["mode"] == "?");
  CHECK(j["state"] == "?");
}

TEST_CASE("fault bits and words become names, for the motor's model") {
  client::MotorView m = shoulder();
  m.fault_bits = 0x01;  // under-voltage in the feedback frame's fault bits
  const json j = client::motor_json(m);
  REQUIRE(j["faults"].is_array());
  REQUIRE_FALSE(j["faults"].empty());
  CHECK(j["fault_bits"] == 1);
}

TEST_CASE("a bus's JSON holds each motor's") {
  client::BusView bus{"left", 42, 1'000'000'000, {shoulder(), shoulder()}};
  const json j = client::bus_json(bus);
  CHECK(j["sequence"] == 42);
  CHECK(j["motors"].size() == 2);
  CHECK(j["motors"][1]["name"] == "shoulder");
}

TEST_CASE("an event's time is UTC to the millisecond") {
  const client::EventView e{"left", "shoulder", "fault", "over temperature", 1'766'561'400'123'000'000};
  const json j = client::event_json(e);
  CHECK(j["time"] == "2025-12-24T07:30:00.123Z");
  CHECK(j["kind"] == "fault");
  CHECK(j["motor"] == "shoulder");
}

TEST_CASE("the layout form is what a motor is, without its state") {
  const json j = client::motor_layout_json(shoulder());
  CHECK(j == json{{"bus", "left"}, {"name", "shoulder"}, {"id", 3}, {"model", "rs-03"}, {"mode", "position"}});
}

TEST_CASE("the diagnostics form names its fields as the IDL does") {
  robstride::dds::msg::BusDiagnostics d{};
  robstride::dds::set_text(d.can_interface, "can0");
  const json j = client::diagnostics_json(d);
  CHECK(j["can_interface"] == "can0");
  CHECK_FALSE(j.contains("interface"));
  CHECK(j.contains("dropped_samples"));
}
