// SPDX-License-Identifier: Apache-2.0
// robstrided: wires the libraries together. Parses the configuration, opens
// each bus (SocketCAN with its lock, or an in-process simulated bus), runs one
// bus thread per bus, logs what the buses report, and on SIGINT/SIGTERM stops
// every motor and exits. run() reads as its phases; each is a function below or
// in the daemon's files beside this one.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "bus_monitor.hpp"
#include "buses.hpp"
#include "command_line.hpp"
#include "config_reload.hpp"
#include "exit_codes.hpp"
#include "fleet_status.hpp"
#include "logging.hpp"
#include "robstride/config/daemon_config.hpp"
#include "robstride/config/yaml_reader.hpp"
#include "robstride/core/realtime.hpp"
#include "robstride/core/thread_death.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/cyclone_log.hpp"
#include "robstride/dds/default_config.hpp"
#include "robstride/security/identity.hpp"
#include "service_notifier.hpp"
#include "service_supervisor.hpp"
#include "startup.hpp"

namespace {

using namespace robstride;
using namespace robstrided;

constexpr std::int64_t kStatsPeriodNs = 60'000'000'000;  // one statistics line per bus a minute at info
constexpr std::int64_t kReadyWithinNs = 5'000'000'000;   // motors that have not answered by then are reported
constexpr std::int64_t kTickNs = 250'000'000;            // supervisor checks (and at least 4 per watchdog period)

// State samples per second: as configured, or the fastest motor's rate.
double state_rate(const config::DaemonConfig& config) {
  if (config.dds.state_rate_hz > 0) {
    return config.dds.state_rate_hz;
  }
  double fastest = 1;
  for (const auto& bus : config.buses) {
    for (const auto& m : bus.motors) {
      fastest = std::max(fastest, m.rate_hz);
    }
  }
  return fastest;
}

// SIGHUP: re-reads the configuration; a running motor takes new limits, command timeout and
// timeout action at once; every other change is listed as needing a restart. A file that
// does not load changes nothing.
void reload(const std::string& path, const std::string& startup_text, const config::DaemonConfig& running,
            std::vector<std::vector<LiveSettings>>& applied, dds::Bridge& bridge, spdlog::logger& log) {
  std::string text;
  config::DaemonConfig fresh;
  try {
    text = config::read_text_file(path, "configuration");
    fresh = config::parse_daemon_config(text, path);
  } catch (const config::ConfigError& e) {
    log.error("reload: {}; nothing changed, the daemon runs on with the configuration it had", e.what());
    return;
  }
  const auto plan = plan_reload(startup_text, text, running, fresh, applied);
  for (const auto& update : plan.updates) {
    bridge.submit_own(update.bus, live_update_request(update.motor, update.settings));
    applied[update.bus][update.motor] = update.settings;
    log.info("reload: {}: new limits, command_timeout_ms, on_timeout and damp_kd sent to its bus", update.name);
  }
  if (!plan.needs_restart.empty()) {
    log.warn("reload: not applied, needs a restart (systemctl restart robstrided): {}",
             fmt::join(plan.needs_restart, ", "));
  }
  if (plan.updates.empty() && plan.needs_restart.empty()) {
    log.info("reload: {} has no change that the daemon does not already run with", path);
  }
}

// SIGINT, SIGTERM and SIGHUP, blocked here so that every thread started later has them blocked
// too: only the main thread takes them, with sigtimedwait.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

// What the log says before any bus opens: where the DDS configuration came from, an identity that
// expires soon, what the kernel refused of the realtime settings.
void log_start(spdlog::logger& log, const std::string& dds_config_note, const Startup& startup) {
  if (!dds_config_note.empty()) {
    log.info("{}", dds_config_note);
  }
  const auto& identity = startup.identity;
  if (identity && identity->days_left() < security::kExpiryWarningDays) {
    log.warn(
        "dds.security: identity {} expires on {} UTC, in {} day(s); after that no client can reach the daemon. "
        "Make a new keystore and deploy it before then (docs/security.md, \"Rotating a key\")",
        identity->name, identity->not_after, identity->days_left());
  }
  for (const auto& problem : core::apply_memory_lock(startup.config.realtime)) {
    log.warn("realtime: {}", problem);
  }
}

dds::BridgeSettings bridge_settings(const Startup& startup, const core::ThreadDeathHandler& on_thread_death) {
  dds::BridgeSettings settings;
  settings.domain = startup.config.dds.domain;
  settings.topic_prefix = startup.config.dds.topic_prefix;
  settings.state_rate_hz = state_rate(startup.config);
  settings.diagnostics_rate_hz = startup.config.dds.diagnostics_rate_hz;
  settings.on_thread_death = on_thread_death;
  if (startup.identity) {
    settings.security = startup.identity->files;
  }
  return settings;
}

// What the supervisor watches of each bus: the last step of its thread.
std::vector<SupervisedBus> supervised(const std::vector<Bus>& buses) {
  std::vector<SupervisedBus> out;
  for (const auto& bus : buses) {
    const core::BusThread* thread = bus.thread.get();
    out.push_back(SupervisedBus{bus.loop->settings().name, [thread] { return thread->last_step_ns(); },
                                stall_after_ns(bus.loop->settings())});
  }
  return out;
}

// What a reload compares against: each motor's live settings as the daemon started with them.
std::vector<std::vector<LiveSettings>> started_settings(const config::DaemonConfig& config) {
  std::vector<std::vector<LiveSettings>> applied;
  for (const auto& bus : config.buses) {
    applied.emplace_back();
    for (const auto& m : bus.motors) {
      applied.back().push_back(live_settings(m));
    }
  }
  return applied;
}

// Until SIGINT or SIGTERM: SIGHUP reloads, and the supervisor ticks (READY, STATUS and the
// watchdog pings to systemd). Returns the signal that ended it.
int serve(const sigset_t& stop_signals, const std::string& config_path, const Startup& startup, dds::Bridge& bridge,
          ServiceSupervisor& supervisor, const core::ThreadDeathHandler& on_thread_death, spdlog::logger& log) {
  auto applied = started_settings(startup.config);
  const auto watchdog = systemd_watchdog_ns();
  const std::int64_t tick_ns = watchdog ? std::min(kTickNs, *watchdog / 4) : kTickNs;
  const timespec tick{tick_ns / 1'000'000'000, tick_ns % 1'000'000'000};
  const MonotonicClock clock;
  int signal_number = 0;
  core::run_guarded("main", on_thread_death, [&] {
    while (signal_number != SIGINT && signal_number != SIGTERM) {
      core::fault_point("main");
      signal_number = sigtimedwait(&stop_signals, nullptr, &tick);
      if (signal_number == SIGHUP) {
        reload(config_path, startup.text, startup.config, applied, bridge, log);
      }
      const bool was_ready = supervisor.ready();
      supervisor.tick(clock.now_ns());
      if (!was_ready && supervisor.ready()) {
        log.info("ready: {}", supervisor.status());
      }
    }
  });
  return signal_number;
}

// Says how the stop went and chooses the exit status.
int report_stop(spdlog::logger& log, const StopOutcome& outcome, int signal_number, std::size_t motors,
                bool thread_died) {
  if (!outcome.offline.empty()) {
    log.warn(
        "signal {}: {} offline when the stop began, not stopped by the daemon (their own canTimeout stops "
        "them if they are powered): {}",
        signal_number,
        outcome.offline.size() == 1 ? "one motor was" : fmt::format("{} motors were", outcome.offline.size()),
        fmt::join(outcome.offline, ", "));
  }
  if (outcome.unconfirmed.empty()) {
    log.info("signal {}: stopped {} of {} motor(s)", signal_number, outcome.confirmed, motors);
  } else {
    log.error(
        "signal {}: stopped {} of {} motor(s); online but no stop confirmation from: {}; check them before "
        "anyone goes near",
        signal_number, outcome.confirmed, motors, fmt::join(outcome.unconfirmed, ", "));
  }
  spdlog::shutdown();
  if (!outcome.unconfirmed.empty()) {
    return kExitUnconfirmed;
  }
  return thread_died ? kExitThreadDied : kExitStopped;
}

int run(int argc, char** argv) {
  const std::string dds_config_note = dds::default_to_installed_config();
  dds::apply_sample_limits();
  const auto parsed = parse_command_line(argc, argv);
  if (const int* exit_status = std::get_if<int>(&parsed)) {
    return *exit_status;
  }
  const auto& options = std::get<DaemonOptions>(parsed);
  const auto startup = load_startup(options.config_path, options.domain);
  if (!startup) {
    return kExitStartup;
  }
  if (options.check) {
    print_check(*startup, options.config_path);
    return kExitStopped;
  }

  const sigset_t stop_signals = block_stop_signals();
  const auto log = make_logger(options.log_level);
  const dds::CycloneLogRoute cyclone_log([&log](dds::CycloneLogLevel severity, std::string_view line) {
    log->log(severity == dds::CycloneLogLevel::error     ? spdlog::level::err
             : severity == dds::CycloneLogLevel::warning ? spdlog::level::warn
                                                         : spdlog::level::info,
             "{}", line);
  });
  log_start(*log, dds_config_note, *startup);
  // A thread that dies logs why and asks for the stop SIGTERM gives: every motor stopped and confirmed.
  std::atomic<bool> thread_died{false};
  const core::ThreadDeathHandler on_thread_death = [&log, &thread_died](std::string_view thread,
                                                                        std::string_view what) {
    thread_died.store(true);
    log->critical("thread {} ended by an exception: {}; stopping every motor, then exiting with code {}", thread, what,
                  kExitThreadDied);
    kill(getpid(), SIGTERM);
  };

  const config::DaemonConfig& config = startup->config;
  const MonotonicClock clock;
  auto buses = start_buses(config, clock, on_thread_death, *log);
  if (!buses) {
    return kExitStartup;
  }
  std::size_t motors = 0;
  std::vector<core::BusLoop*> loops;
  std::vector<const core::BusSettings*> settings;
  for (auto& bus : *buses) {
    motors += bus.loop->settings().motors.size();
    loops.push_back(bus.loop.get());
    settings.push_back(&bus.loop->settings());
  }
  FleetStatus fleet(buses->size());
  BusMonitor monitor(settings, *log, kStatsPeriodNs, &fleet);
  const dds::BridgeSettings bridge_config = bridge_settings(*startup, on_thread_death);
  dds::Bridge bridge(bridge_config, loops, &monitor);
  bridge.start();
  log->info(
      "running {} bus(es), {} motor(s); DDS domain {}, topics {}*, state at {} Hz, DDS Security {}; stop with SIGINT "
      "or SIGTERM",
      buses->size(), motors, config.dds.domain, config.dds.topic_prefix, bridge_config.state_rate_hz,
      startup->identity ? fmt::format("on as {}", startup->identity->name) : std::string("off"));
  SystemdNotifier notifier;
  ServiceSupervisor supervisor(supervised(*buses), motors, fleet, notifier, clock.now_ns(), kReadyWithinNs);

  const int signal_number =
      serve(stop_signals, options.config_path, *startup, bridge, supervisor, on_thread_death, *log);
  supervisor.stopping();
  monitor.stopping();
  const StopOutcome outcome = stop_buses(*buses);
  bridge.stop();  // after the bus threads: the last events and the final state go out
  return report_stop(*log, outcome, signal_number, motors, thread_died.load());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstrided: " << e.what() << '\n';
    return kExitStartup;
  }
}
