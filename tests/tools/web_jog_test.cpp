// SPDX-License-Identifier: Apache-2.0
// The gateway's jog streams: what keeps one going, and everything that ends it.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "jog.hpp"

namespace core = robstride::core;
using nlohmann::json;
using robstride_web::Jog;
using robstride_web::JogStreams;
using Clock = JogStreams::Clock;

namespace {

Jog jog_of(const std::string& motor, float position, bool start = true) {
  Jog jog;
  REQUIRE_FALSE(robstride_web::parse_jog(
      json{{"motor", motor}, {"mode", "position"}, {"position", position}, {"start", start}}, jog));
  return jog;
}

std::vector<robstride::client::BusView> state(core::Lifecycle shoulder) {
  robstride::client::MotorView m;
  m.bus = "arm";
  m.name = "shoulder";
  m.id = 1;
  m.lifecycle = shoulder;
  return {robstride::client::BusView{"arm", 1, 0, {m}}};
}

struct Page {
  std::vector<json> heard;
  JogStreams::Notify notify() {
    return [this](const json& m) { heard.push_back(m); };
  }
  [[nodiscard]] std::string last_reason() const { return heard.empty() ? "" : heard.back().value("reason", ""); }
};

}  // namespace

TEST_CASE(
    "jog: a stream sends its newest setpoint while the page keeps it alive, and stops 200 ms after it goes quiet") {
  JogStreams streams;
  Page page;
  const auto t0 = Clock::now();
  CHECK(streams.hold(1, jog_of("shoulder", 0.1F), t0, page.notify()) == JogStreams::Outcome::started);
  REQUIRE(page.heard.size() == 1);
  CHECK(page.heard[0]["active"] == true);
  CHECK(streams.hold(1, jog_of("shoulder", 0.2F, false), t0 + std::chrono::milliseconds(100), page.notify()) ==
        JogStreams::Outcome::updated);
  const auto sent = streams.due(t0 + std::chrono::milliseconds(290), state(core::Lifecycle::disabled));
  REQUIRE(sent.size() == 1);
  CHECK(sent[0].position == 0.2F);
  CHECK(streams.due(t0 + std::chrono::milliseconds(301), state(core::Lifecycle::disabled)).empty());
  CHECK(streams.size() == 0);
  CHECK(page.heard.back()["active"] == false);
  CHECK_THAT(page.last_reason(), Catch::Contains("no keep-alive from the page within 200 ms"));
}

TEST_CASE("jog: a motor that was enabled and no longer is ends its stream: a re-enable never finds it driven") {
  for (const auto after : {core::Lifecycle::disabled, core::Lifecycle::fault, core::Lifecycle::timeout,
                           core::Lifecycle::estop, core::Lifecycle::offline}) {
    CAPTURE(static_cast<int>(after));
    JogStreams streams;
    Page page;
    const auto t0 = Clock::now();
    streams.hold(1, jog_of("shoulder", 0.1F), t0, page.notify());
    CHECK(streams.due(t0, state(core::Lifecycle::disabled)).size() == 1);  // streaming before the enable is fine
    CHECK(streams.due(t0, state(core::Lifecycle::enabled)).size() == 1);
    CHECK(streams.due(t0, state(after)).empty());
    CHECK(streams.size() == 0);
    CHECK_THAT(page.last_reason(), Catch::Contains("shoulder is") && Catch::Contains("stopped streaming"));
  }
}

TEST_CASE("jog: another page cannot take a motor's stream, a page closing ends its own, stops end them at once") {
  JogStreams streams;
  Page first;
  Page second;
  const auto t0 = Clock::now();
  REQUIRE(streams.hold(1, jog_of("shoulder", 0.1F), t0, first.notify()) == JogStreams::Outcome::started);
  CHECK(streams.hold(2, jog_of("shoulder", 2.0F), t0, second.notify()) == JogStreams::Outcome::taken);
  CHECK(streams.due(t0, state(core::Lifecycle::enabled))[0].position == 0.1F);
  CHECK(streams.stop_session(2, "closed") == 0);
  CHECK(streams.stop_session(1, "the page's connection closed") == 1);
  CHECK(streams.size() == 0);
  CHECK(first.last_reason() == "the page's connection closed");

  streams.hold(1, jog_of("shoulder", 0.1F), t0, first.notify());
  CHECK(streams.stop("shoulder", "disabled") == 1);
  streams.hold(1, jog_of("shoulder", 0.1F), t0, first.notify());
  CHECK(streams.stop_all("the e-stop") == 1);
  CHECK(streams.due(t0, state(core::Lifecycle::enabled)).empty());
  // A keep-alive that was on its way when the e-stop ended the stream does not start it again.
  CHECK(streams.hold(1, jog_of("shoulder", 0.1F, false), t0, first.notify()) == JogStreams::Outcome::not_streaming);
  CHECK(streams.size() == 0);
}

TEST_CASE("jog: streams are bounded, and a jog with a bad field is refused with why") {
  JogStreams streams;
  Page page;
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < JogStreams::kMaxStreams; ++i) {
    REQUIRE(streams.hold(1, jog_of("m" + std::to_string(i), 0), t0, page.notify()) == JogStreams::Outcome::started);
  }
  CHECK(streams.hold(1, jog_of("one_more", 0), t0, page.notify()) == JogStreams::Outcome::full);
  Jog jog;
  CHECK(robstride_web::parse_jog(json{{"motor", "shoulder"}, {"mode", "warp"}}, jog).value_or("").find("'mode'") !=
        std::string::npos);
  CHECK(robstride_web::parse_jog(json{{"motor", "shoulder"}, {"mode", "mit"}, {"kp", -1}}, jog).has_value());
  CHECK(robstride_web::parse_jog(json{{"motor", "shoulder"}, {"mode", "mit"}, {"position", "far"}}, jog).has_value());
  CHECK(robstride_web::parse_jog(json{{"motor", "shoulder"}, {"mode", "velocity"}, {"velocity", 1e300}}, jog)
            .has_value());
  CHECK(robstride_web::parse_jog(json{{"mode", "mit"}}, jog).has_value());
  REQUIRE_FALSE(robstride_web::parse_jog(
      json{{"motor", "shoulder"}, {"mode", "mit"}, {"position", 0.5}, {"kp", 20}, {"kd", 1}}, jog));
  CHECK(jog.setpoint.kp == 20.0F);
}
