// SPDX-License-Identifier: Apache-2.0
// Bus loops on their own threads, as robstrided runs them, against simulated motors
// streaming MIT setpoints: the period error (slot lateness) p50/p99/max, CPU time per
// motor-cycle and the process RSS (--sims-only: the simulated buses alone), as one JSON line. scripts/bench runs it
// next to cyclictest at the same period and priority.
#include <fmt/format.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "answering_port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace {

using namespace robstride;

core::BusSettings bus_of(int index, int motors, double rate_hz, core::SchedulePlan schedule) {
  core::BusSettings bus;
  bus.name = fmt::format("bench{}", index);
  bus.schedule = schedule;
  for (int i = 1; i <= motors; ++i) {
    core::MotorSettings m;
    m.name = fmt::format("m{}", i);
    m.id = static_cast<std::uint8_t>(i);
    m.spec = protocol::model_spec(protocol::Model::rs00);
    m.rate_hz = rate_hz;
    m.limits = core::limits_from_ranges(m.spec.ranges);
    m.command_timeout_ms = 60'000;  // one setpoint holds for the whole run
    m.enable_on_start = true;
    bus.motors.push_back(m);
  }
  return bus;
}

long max_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A "Name:   123 kB" line of /proc/self/status, in KiB (0 when missing).
long status_kb(const std::string& name) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.starts_with(name + ":")) {
      return std::stol(line.substr(name.size() + 1));
    }
  }
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"loop_timing: a robstrided bus loop against simulated motors"};
  int motors = 4;
  double rate_hz = 1000;
  double seconds = 10;
  int priority = 0;
  int buses = 1;
  app.add_option("--motors", motors, "Simulated motors, over all buses")->check(CLI::Range(1, 64));
  app.add_option("--buses", buses, "Buses (each its own thread), motors split evenly")->check(CLI::Range(1, 8));
  app.add_option("--rate", rate_hz, "Each motor's rate, Hz")->check(CLI::Range(1.0, 2000.0));
  app.add_option("--seconds", seconds, "How long to measure")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority of the bus thread (0: none)")->check(CLI::Range(0, 99));
  std::string schedule_name = "spread";
  app.add_option("--schedule", schedule_name, "Each bus's schedule: spread or grouped")
      ->check(CLI::IsMember(core::names_in(core::kSchedulePlans)));
  bool sims_only = false;
  app.add_flag("--sims-only", sims_only, "Start only the simulated buses (their share of the RSS)");
  bool answer_in_port = false;
  app.add_flag("--answer-in-port", answer_in_port,
               "The simulated motors answer inside each bus's port, with no simulator thread: the loop "
               "without the simulators' wake-ups on the same CPUs")
      ->excludes("--sims-only");
  CLI11_PARSE(app, argc, argv);
  const core::SchedulePlan schedule = core::schedule_plan_named(schedule_name).value_or(core::SchedulePlan::spread);
  const long baseline_rss_kb = status_kb("VmRSS");

  if (motors % buses != 0) {
    fmt::print(stderr, "loop_timing: --motors {} does not split evenly over --buses {}\n", motors, buses);
    return 2;
  }
  // One simulated bus, loop and thread per bus; each bus its own set of motors.
  struct Bus {
    explicit Bus(const sim::SimBusConfig& config, const Clock& clock) : sim(config, clock) {}
    sim::SimBus sim;
    std::unique_ptr<can::Port> port;
    std::unique_ptr<core::BusLoop> loop;
    std::unique_ptr<core::BusThread> thread;
    std::optional<core::BusOutbox> outbox;  // the motors' lifecycle at the end of the run
  };
  const MonotonicClock clock;
  std::vector<std::unique_ptr<Bus>> all;
  std::vector<std::string> problems;
  core::RealtimeSettings realtime;
  realtime.priority = priority;
  std::vector<core::BusSettings> all_settings;
  all_settings.reserve(static_cast<std::size_t>(buses));
  for (int b = 0; b < buses; ++b) {
    all_settings.push_back(bus_of(b, motors / buses, rate_hz, schedule));
  }
  core::stagger_buses(all_settings);  // as the daemon does
  for (int b = 0; b < buses; ++b) {
    auto bus = std::make_unique<Bus>(sim::SimBusConfig{}, clock);
    const core::BusSettings& settings = all_settings[static_cast<std::size_t>(b)];
    std::vector<sim::MotorConfig> motor_configs;
    for (const auto& m : settings.motors) {
      motor_configs.push_back(sim::default_motor_config(m.spec.model, m.id));
    }
    if (answer_in_port) {
      bus->port = std::make_unique<bench::AnsweringPort>(motor_configs, clock);
    } else {
      for (const sim::MotorConfig& config : motor_configs) {
        bus->sim.add_motor(config);
      }
      bus->port = bus->sim.connect("robstrided");
      bus->sim.start();
    }
    if (sims_only) {
      all.push_back(std::move(bus));
      continue;
    }
    bus->loop = std::make_unique<core::BusLoop>(settings, *bus->port, clock.now_ns());
    core::BusInbox inbox = bus->loop->take_inbox();
    bus->outbox.emplace(bus->loop->take_outbox());
    bus->thread = std::make_unique<core::BusThread>(*bus->loop);
    for (const auto& p : bus->thread->start(realtime)) {
      problems.push_back(p);
    }
    for (std::size_t i = 0; i < bus->loop->motor_count(); ++i) {
      core::Setpoint hold;
      hold.mode = core::ControlMode::mit;
      hold.kp = 5.0F;
      hold.kd = 0.5F;
      hold.sequence = 1;
      inbox.post(i, hold);
    }
    all.push_back(std::move(bus));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  int enabled = 0;  // a row whose motors never enabled measured another loop
  for (auto& bus : all) {
    if (bus->outbox && bus->outbox->take_snapshot()) {
      const core::BusSnapshot& snapshot = bus->outbox->snapshot();
      enabled += static_cast<int>(
          std::count_if(snapshot.motors.begin(), snapshot.motors.begin() + snapshot.count,
                        [](const core::MotorStatus& m) { return m.lifecycle == core::Lifecycle::enabled; }));
    }
  }
  const long rss_kb = status_kb("VmRSS");
  const long rss_anon_kb = status_kb("RssAnon");
  const long rss_file_kb = status_kb("RssFile");
  std::int64_t cpu_ns = 0;
  for (auto& bus : all) {
    cpu_ns += bus->thread ? bus->thread->cpu_time_ns() : 0;
  }
  core::LatenessSummary worst;
  std::uint64_t slots = 0;
  std::uint64_t overruns = 0;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t queue_full = 0;
  std::uint64_t steps = 0;
  for (auto& bus : all) {
    if (!bus->thread) {
      bus->sim.stop();
      continue;
    }
    bus->thread->request_shutdown();
    bus->thread->join();
    bus->sim.stop();
    const core::LatenessSummary l = bus->loop->lifetime_lateness();
    worst.p50_ns = std::max(worst.p50_ns, l.p50_ns);
    worst.p99_ns = std::max(worst.p99_ns, l.p99_ns);
    worst.max_ns = std::max(worst.max_ns, l.max_ns);
    slots += l.count;
    const core::BusLoopStats& stats = bus->loop->stats();
    overruns += stats.overruns;
    sent += stats.frames_sent;
    received += stats.frames_received;
    queue_full += stats.send_queue_full;
    steps += stats.steps;
  }
  const auto cycles = static_cast<double>(slots);
  // Percentiles are each bus's own; over several buses the worst bus is reported.
  nlohmann::json out{{"motors", motors},
                     {"buses", buses},
                     {"schedule", schedule_name},
                     {"sims_only", sims_only},
                     {"answer_in_port", answer_in_port},
                     {"rate_hz", rate_hz},
                     {"seconds", seconds},
                     {"priority", priority},
                     {"realtime_problems", problems},
                     {"slots", slots},
                     {"motors_enabled", enabled},
                     {"p50_us", static_cast<double>(worst.p50_ns) / 1000.0},
                     {"p99_us", static_cast<double>(worst.p99_ns) / 1000.0},
                     {"max_us", static_cast<double>(worst.max_ns) / 1000.0},
                     {"overruns", overruns},
                     {"frames_sent", sent},
                     {"frames_received", received},
                     {"send_queue_full", queue_full},
                     {"steps", steps},
                     {"cpu_us_per_motor_cycle", cycles > 0 ? static_cast<double>(cpu_ns) / 1000.0 / cycles : 0.0},
                     {"max_rss_kb", max_rss_kb()},
                     {"baseline_rss_kb", baseline_rss_kb},
                     {"rss_kb", rss_kb},
                     {"rss_anon_kb", rss_anon_kb},
                     {"rss_file_kb", rss_file_kb}};
  fmt::print("{}\n", out.dump());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "loop_timing: {}\n", e.what());
    return 1;
  }
}
