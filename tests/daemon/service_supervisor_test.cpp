// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "service_supervisor.hpp"

namespace {

using robstrided::BusCounts;
using robstrided::FleetStatus;
using robstrided::ServiceSupervisor;
using robstrided::SupervisedBus;

constexpr std::int64_t kMs = 1'000'000;

struct RecordingNotifier final : robstrided::ServiceNotifier {
  void notify(const std::string& assignments) override { sent.push_back(assignments); }
  [[nodiscard]] std::size_t count(const std::string& prefix) const {
    std::size_t n = 0;
    for (const auto& s : sent) {
      n += s.rfind(prefix, 0) == 0 ? 1U : 0U;
    }
    return n;
  }
  std::vector<std::string> sent;
};

// One bus of two motors whose loop last stepped at `last_step`.
struct Rig {
  Rig()
      : supervisor({SupervisedBus{"arm", [this] { return last_step.load(); }, 500 * kMs}}, 2, fleet, notifier, 0,
                   5000 * kMs) {}
  std::atomic<std::int64_t> last_step{0};
  FleetStatus fleet{1};
  RecordingNotifier notifier;
  ServiceSupervisor supervisor;
};

BusCounts counts(std::size_t online, std::size_t configured) {
  BusCounts c;
  c.motors = 2;
  c.online = online;
  c.configured = configured;
  return c;
}

}  // namespace

TEST_CASE("READY=1 comes once, when every motor is configured, with the summary") {
  Rig rig;
  rig.fleet.update(0, counts(2, 1));
  rig.last_step = 100 * kMs;
  rig.supervisor.tick(100 * kMs);
  CHECK_FALSE(rig.supervisor.ready());
  CHECK(rig.notifier.count("READY=1") == 0);
  rig.fleet.update(0, counts(2, 2));
  rig.last_step = 200 * kMs;
  rig.supervisor.tick(200 * kMs);
  rig.last_step = 300 * kMs;
  rig.supervisor.tick(300 * kMs);
  CHECK(rig.notifier.count("READY=1") == 1);
  CHECK(std::find(rig.notifier.sent.begin(), rig.notifier.sent.end(),
                  "READY=1\nSTATUS=1 bus(es), 2/2 motor(s) online, 2 configured, 0 enabled, 0 faulted") !=
        rig.notifier.sent.end());
}

TEST_CASE("a motor that never answers delays READY only until the deadline, and the status says so") {
  Rig rig;
  rig.fleet.update(0, counts(1, 1));
  rig.last_step = 4900 * kMs;
  rig.supervisor.tick(4900 * kMs);
  CHECK_FALSE(rig.supervisor.ready());
  rig.last_step = 5000 * kMs;
  rig.supervisor.tick(5000 * kMs);
  CHECK(rig.supervisor.ready());
  CHECK(rig.supervisor.status() == "1 bus(es), 1/2 motor(s) online, 1 configured, 0 enabled, 0 faulted");
}

TEST_CASE("a stalled bus thread stops the watchdog pings until it steps again") {
  Rig rig;
  rig.fleet.update(0, counts(2, 2));
  rig.last_step = 100 * kMs;
  rig.supervisor.tick(100 * kMs);
  rig.supervisor.tick(350 * kMs);
  CHECK(rig.notifier.count("WATCHDOG=1") == 2);
  rig.supervisor.tick(700 * kMs);  // 600 ms without a step: stalled
  CHECK(rig.notifier.count("WATCHDOG=1") == 2);
  CHECK(rig.supervisor.status() == "bus thread stalled, no loop step for: arm (600 ms); watchdog pings stopped");
  rig.last_step = 900 * kMs;
  rig.supervisor.tick(950 * kMs);
  CHECK(rig.notifier.count("WATCHDOG=1") == 3);
  CHECK(rig.supervisor.status().rfind("1 bus(es), 2/2 motor(s) online", 0) == 0);
}

TEST_CASE("a loop that never stepped counts as stalled from the start, and READY waits for it") {
  Rig rig;
  rig.fleet.update(0, counts(2, 2));
  rig.supervisor.tick(600 * kMs);
  CHECK_FALSE(rig.supervisor.ready());
  CHECK(rig.notifier.count("WATCHDOG=1") == 0);
}

TEST_CASE("STATUS= is sent only when the summary changes") {
  Rig rig;
  rig.fleet.update(0, counts(2, 2));
  for (std::int64_t t = 100 * kMs; t <= 500 * kMs; t += 100 * kMs) {
    rig.last_step = t;
    rig.supervisor.tick(t);
  }
  CHECK(rig.notifier.count("STATUS=") == 0);  // the first summary went with READY=1
  rig.fleet.update(0, counts(1, 1));
  rig.last_step = 600 * kMs;
  rig.supervisor.tick(600 * kMs);
  CHECK(rig.notifier.count("STATUS=") == 1);
}
