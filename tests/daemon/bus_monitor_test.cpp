// SPDX-License-Identifier: Apache-2.0
#include "bus_monitor.hpp"

#include <spdlog/sinks/ostream_sink.h>

#include <catch2/catch.hpp>
#include <memory>
#include <sstream>

namespace {

namespace core = robstride::core;

struct Monitored {
  explicit Monitored(std::string interface, std::size_t motors = 3) {
    settings.name = "arm";
    settings.interface = std::move(interface);
    for (std::size_t i = 0; i < motors; ++i) {
      core::MotorSettings m;
      m.name = "m" + std::to_string(i);
      m.id = static_cast<std::uint8_t>(i + 1);
      settings.motors.push_back(m);
    }
    log.set_pattern("%l %v");
  }

  void event(std::size_t motor, core::Lifecycle from, core::Lifecycle to, std::int64_t time_ns) {
    core::BusMotorEvent e;
    e.motor = static_cast<std::uint8_t>(motor);
    e.event.from = from;
    e.event.to = to;
    e.event.reason = to == core::Lifecycle::offline ? core::Reason::missed_replies : core::Reason::answered_again;
    e.event.time_ns = time_ns;
    monitor.on_event(0, e);
  }

  void offline(std::size_t motor, std::int64_t time_ns) {
    event(motor, core::Lifecycle::disabled, core::Lifecycle::offline, time_ns);
  }

  void online(std::size_t motor, std::int64_t time_ns) {
    event(motor, core::Lifecycle::offline, core::Lifecycle::disabled, time_ns);
  }

  void snapshot(std::uint64_t overruns, std::int64_t time_ns) {
    core::BusSnapshot s;
    s.count = settings.motors.size();
    s.time_ns = time_ns;
    s.stats.overruns = overruns;
    monitor.on_snapshot(0, s);
  }

  [[nodiscard]] int lines_with(const std::string& text) const {
    const std::string all = out.str();
    int n = 0;
    for (std::size_t at = all.find(text); at != std::string::npos; at = all.find(text, at + 1)) {
      ++n;
    }
    return n;
  }

  [[nodiscard]] int together_lines() const {
    const std::string text = out.str();
    int n = 0;
    for (std::size_t at = text.find("went offline within"); at != std::string::npos;
         at = text.find("went offline within", at + 1)) {
      ++n;
    }
    return n;
  }

  core::BusSettings settings;
  std::ostringstream out;
  spdlog::logger log{"test", std::make_shared<spdlog::sinks::ostream_sink_st>(out)};
  robstrided::BusMonitor monitor{{&settings}, log, 60'000'000'000};
};

}  // namespace

TEST_CASE("every motor of a bus offline at once is said once, as one shared cause") {
  Monitored m("can0");
  m.offline(0, 1'000'000'000);
  m.offline(1, 1'010'000'000);
  CHECK(m.together_lines() == 0);
  m.offline(2, 1'020'000'000);
  CHECK(m.together_lines() == 1);
  CHECK_THAT(m.out.str(), Catch::Contains("warning bus arm (can0): all 3 motors went offline within 20 ms"));
  CHECK_THAT(m.out.str(), Catch::Contains("robstridectl bus-check can0"));
  m.offline(2, 1'030'000'000);  // said already
  CHECK(m.together_lines() == 1);

  SECTION("and again after one came back and they all went again") {
    m.event(1, core::Lifecycle::offline, core::Lifecycle::disabled, 2'000'000'000);
    m.offline(1, 2'100'000'000);
    CHECK(m.together_lines() == 1);  // the same outage, still: said once
    m.event(0, core::Lifecycle::offline, core::Lifecycle::disabled, 3'000'000'000);
    m.event(1, core::Lifecycle::offline, core::Lifecycle::disabled, 3'000'000'000);
    m.event(2, core::Lifecycle::offline, core::Lifecycle::disabled, 3'000'000'000);
    m.offline(0, 4'000'000'000);
    m.offline(1, 4'000'000'000);
    m.offline(2, 4'100'000'000);
    CHECK(m.together_lines() == 2);
  }
}

TEST_CASE("motors going offline one by one over seconds are each their own story") {
  Monitored m("can0");
  m.offline(0, 1'000'000'000);
  m.offline(1, 2'000'000'000);
  m.offline(2, 3'000'000'000);
  CHECK(m.together_lines() == 0);
}

TEST_CASE("on a simulated bus, all offline together points at a busy host") {
  Monitored m("sim");
  for (std::size_t i = 0; i < 3; ++i) {
    m.offline(i, 5'000'000);
  }
  CHECK_THAT(m.out.str(), Catch::Contains("the host was too busy to run the simulator"));
}

TEST_CASE("a bus of one motor says nothing more than that motor's own event") {
  Monitored m("can0", 1);
  m.offline(0, 5'000'000);
  CHECK(m.together_lines() == 0);
}

TEST_CASE("a motor flapping 200 times in 2 s is a few lines and one summary, naming host overruns") {
  Monitored m("can0");
  m.snapshot(0, 1'000'000);
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 100; ++i) {
    m.offline(0, t);
    m.online(0, t + 10'000'000);
    t += 20'000'000;
    m.snapshot(3 * static_cast<std::uint64_t>(i), t);  // the bus thread overruns all along
  }
  CHECK(m.lines_with("m0 (arm:1): ") == static_cast<int>(robstrided::FlapWatch::kLoggedPerWindow));
  CHECK(m.lines_with("offline/online changes") == 0);  // its window has not ended yet
  m.snapshot(400, 1'000'000'000 + robstrided::FlapWatch::kWindowNs);
  CHECK(m.lines_with("m0 (arm:1): 200 offline/online changes within 10 s (196 of those lines held back)") == 1);
  CHECK_THAT(m.out.str(), Catch::Contains("overran 400 schedule periods meanwhile: the host is too busy"));
  m.snapshot(500, 1'000'000'000 + 2 * robstrided::FlapWatch::kWindowNs);
  CHECK(m.lines_with("offline/online changes") == 1);  // said once

  SECTION("a later outage of the same motor is logged again as it comes") {
    m.offline(0, 1'000'000'000 + 3 * robstrided::FlapWatch::kWindowNs);
    CHECK(m.lines_with("m0 (arm:1): ") == static_cast<int>(robstrided::FlapWatch::kLoggedPerWindow) + 2);
  }
}

TEST_CASE("a motor flapping without host overruns points at its connector and the wiring") {
  Monitored m("can0");
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 10; ++i) {
    m.offline(1, t);
    m.online(1, t + 10'000'000);
    t += 20'000'000;
  }
  m.snapshot(0, 1'000'000'000 + robstrided::FlapWatch::kWindowNs);
  CHECK(m.lines_with("m1 (arm:2): 20 offline/online changes") == 1);
  CHECK_THAT(m.out.str(), Catch::Contains("its connector, the bus wiring and termination"));
  CHECK_THAT(m.out.str(), !Catch::Contains("overran"));
}

TEST_CASE("all motors offline together while the bus thread overruns names the host, not the wiring") {
  Monitored m("can0");
  m.snapshot(0, 0);
  m.snapshot(345, 1'500'000'000);
  for (std::size_t i = 0; i < 3; ++i) {
    m.offline(i, 1'600'000'000);
  }
  CHECK(m.together_lines() == 1);
  CHECK_THAT(m.out.str(), Catch::Contains("overran 345 schedule periods meanwhile"));
}
