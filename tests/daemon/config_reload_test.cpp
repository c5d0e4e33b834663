// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "config_reload.hpp"

namespace {

namespace config = robstride::config;
using robstrided::LiveSettings;
using robstrided::plan_reload;

const char* const kStart = R"(
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, model: rs-00, limits: {velocity: 10}}
      - {name: elbow, id: 2, model: rs-00}
)";

std::vector<std::vector<LiveSettings>> live_of(const config::DaemonConfig& c) {
  std::vector<std::vector<LiveSettings>> out;
  for (const auto& bus : c.buses) {
    out.emplace_back();
    for (const auto& m : bus.motors) {
      out.back().push_back(robstrided::live_settings(m));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("a reload applies new limits and timeouts live and lists everything else as needing a restart") {
  const auto running = config::parse_daemon_config(kStart, "start.yaml");
  auto applied = live_of(running);
  const std::string changed = R"(
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, model: rs-00, limits: {velocity: 4}, command_timeout_ms: 50, on_timeout: hold,
         rate_hz: 200}
      - {name: elbow, id: 2, model: rs-00}
)";
  const auto fresh = config::parse_daemon_config(changed, "changed.yaml");
  const auto plan = plan_reload(kStart, changed, running, fresh, applied);
  REQUIRE(plan.updates.size() == 1);
  CHECK(plan.updates[0].name == "shoulder");
  CHECK(plan.updates[0].bus == 0);
  CHECK(plan.updates[0].motor == 0);
  CHECK(plan.updates[0].settings.limits.velocity == Approx(4));
  CHECK(plan.updates[0].settings.command_timeout_ms == 50);
  CHECK(plan.updates[0].settings.on_timeout == robstride::core::TimeoutAction::hold);
  CHECK(plan.needs_restart == std::vector<std::string>{"buses[arm].motors[shoulder].rate_hz"});

  // Applied, then the file goes back: the start values are applied again.
  applied[0][0] = plan.updates[0].settings;
  const auto back = plan_reload(kStart, kStart, running, running, applied);
  REQUIRE(back.updates.size() == 1);
  CHECK(back.updates[0].settings == robstrided::live_settings(running.buses[0].motors[0]));
  CHECK(back.needs_restart.empty());
}

TEST_CASE("an unchanged file plans nothing, a new motor needs a restart") {
  const auto running = config::parse_daemon_config(kStart, "start.yaml");
  const auto applied = live_of(running);
  const auto same = plan_reload(kStart, kStart, running, running, applied);
  CHECK(same.updates.empty());
  CHECK(same.needs_restart.empty());
  const std::string more = std::string(kStart) + "      - {name: wrist, id: 3, model: rs-00}\n";
  const auto plan = plan_reload(kStart, more, running, config::parse_daemon_config(more, "more.yaml"), applied);
  CHECK(plan.updates.empty());
  CHECK(plan.needs_restart == std::vector<std::string>{"buses[arm].motors[wrist]"});
}
