// SPDX-License-Identifier: Apache-2.0
// robstrided: wires the libraries together. Parses the configuration, opens
// each bus (SocketCAN with its lock, or an in-process simulated bus), runs one
// bus thread per bus, logs what the buses report, and on SIGINT/SIGTERM stops
// every motor and exits.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "bus_monitor.hpp"
#include "config_reload.hpp"
#include "fleet_status.hpp"
#include "logging.hpp"
#include "robstride/can/bus_lock.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "robstride/cli_docs/cli_docs.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/config/daemon_config.hpp"
#include "robstride/config/yaml_reader.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/core/realtime.hpp"
#include "robstride/core/reply_filters.hpp"
#include "robstride/core/thread_death.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/cyclone_log.hpp"
#include "robstride/dds/default_config.hpp"
#include "robstride/security/identity.hpp"
#include "robstride/security/keystore.hpp"
#include "robstride/sim/sim_bus.hpp"
#include "robstride/version.hpp"
#include "service_notifier.hpp"
#include "service_supervisor.hpp"

namespace {

using namespace robstride;

// Everything one bus needs, kept alive together.
struct Bus {
  std::unique_ptr<sim::SimBus> sim;
  std::optional<can::BusLock> lock;
  std::unique_ptr<can::Port> port;
  std::unique_ptr<core::BusLoop> loop;
  std::unique_ptr<core::BusThread> thread;
};

constexpr std::int64_t kStatsPeriodNs = 60'000'000'000;  // one statistics line per bus a minute at info
constexpr std::int64_t kReadyWithinNs = 5'000'000'000;   // motors that have not answered by then are reported
constexpr std::int64_t kTickNs = 250'000'000;            // supervisor checks (and at least 4 per watchdog period)
constexpr int kExitUsage = 2;                            // a command line it cannot run, as robstridectl says it
constexpr int kExitUnconfirmed = 3;                      // a motor online at the stop did not confirm it
constexpr int kExitThreadDied = 4;                       // a thread ended by an exception; every motor was stopped

// A bus thread counts as stalled after ten of its slowest motor's periods without a step (at least 0.5 s).
std::int64_t stall_after_ns(const core::BusSettings& bus) {
  double slowest_hz = 1000;
  for (const auto& m : bus.motors) {
    slowest_hz = std::min(slowest_hz, core::clock_rate_hz(m));
  }
  return std::max<std::int64_t>(500'000'000, static_cast<std::int64_t>(10e9 / slowest_hz));
}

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

void print_check(const config::DaemonConfig& config, const std::string& path) {
  fmt::print("{}: valid; {} bus(es)\n", path, config.buses.size());
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    const auto& bus = config.buses[i];
    fmt::print("\nbus {} on {} (host id 0x{:02X}), schedule {}, {} motor(s):\n", bus.name, bus.interface, bus.host_id,
               core::schedule_plan_name(bus.schedule), bus.motors.size());
    for (const auto& m : bus.motors) {
      const std::string trigger =
          m.trigger == core::Trigger::setpoint ? fmt::format("  on setpoints, polled at {:.0f} Hz", m.min_rate_hz) : "";
      fmt::print("  {:<16} id {:>3}  {:<9} {:>6.0f} Hz  mode {:<8} timeout {} ms -> {}{}{}\n", m.name, m.id,
                 protocol::model_name(m.spec.model), m.rate_hz, core::control_mode_name(m.mode), m.command_timeout_ms,
                 core::timeout_action_name(m.on_timeout), trigger, m.enable_on_start ? "  enabled at start" : "");
    }
    fmt::print("{}\n", config.budgets[i].arithmetic);
  }
}

// Opens the bus behind `settings`, or says what is wrong.
bool open_bus(const core::BusSettings& settings, const config::DaemonConfig& config, const Clock& clock, Bus& bus) {
  if (settings.interface == "sim") {
    const auto& setup = config.sim_buses.at(settings.name);
    bus.sim = std::make_unique<sim::SimBus>(setup.bus, clock);
    config::add_motors(*bus.sim, setup);
    bus.port = bus.sim->connect("robstrided");
    config::schedule_faults(*bus.sim, setup.faults, clock.now_ns());
    bus.sim->start();
    return true;
  }
  auto lock = can::BusLock::acquire(settings.interface, "robstrided");
  if (!lock.ok()) {
    std::cerr << "robstrided: bus " << settings.name << ": " << lock.error() << '\n';
    return false;
  }
  bus.lock.emplace(std::move(lock).value());
  can::SocketCanOptions options;
  options.filters = core::reply_filters(settings);
  options.bitrate = settings.bitrate;
  auto port = can::SocketCanPort::open(settings.interface, options);
  if (!port.ok()) {
    std::cerr << "robstrided: bus " << settings.name << ": " << port.error().message << '\n';
    return false;
  }
  bus.port = std::move(port).value();
  return true;
}

// SIGHUP: re-reads the configuration; a running motor takes new limits, command timeout and
// timeout action at once; every other change is listed as needing a restart. A file that
// does not load changes nothing.
void reload(const std::string& path, const std::string& startup_text, const config::DaemonConfig& running,
            std::vector<std::vector<robstrided::LiveSettings>>& applied, dds::Bridge& bridge, spdlog::logger& log) {
  std::string text;
  config::DaemonConfig fresh;
  try {
    text = config::read_text_file(path, "configuration");
    fresh = config::parse_daemon_config(text, path);
  } catch (const config::ConfigError& e) {
    log.error("reload: {}; nothing changed, the daemon runs on with the configuration it had", e.what());
    return;
  }
  const auto plan = robstrided::plan_reload(startup_text, text, running, fresh, applied);
  for (const auto& update : plan.updates) {
    bridge.submit_own(update.bus, robstrided::live_update_request(update.motor, update.settings));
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

// --log-level debug: what each bus was set up with, so a log says what ran.
void log_bus_setup(spdlog::logger& log, const core::BusSettings& bus, const core::RealtimeSettings& realtime) {
  log.debug("bus {}: interface {}, host id 0x{:02X}, schedule {}, thread bus:{} at {}, cpus [{}]", bus.name,
            bus.interface, bus.host_id, core::schedule_plan_name(bus.schedule), bus.name,
            realtime.priority > 0 ? fmt::format("SCHED_FIFO {}", realtime.priority) : std::string("SCHED_OTHER"),
            fmt::join(realtime.cpus, ", "));
  for (const auto& m : bus.motors) {
    log.debug(
        "bus {}: motor {} id {} {} mode {} at {} Hz ({} trigger), command timeout {} ms, canTimeout {} ms, "
        "limits position [{}, {}] rad, velocity {} rad/s, torque {} N·m, current {} A",
        bus.name, m.name, m.id, protocol::model_name(m.spec.model), core::control_mode_name(m.mode), m.rate_hz,
        core::trigger_name(m.trigger), m.command_timeout_ms, m.motor_can_timeout_ms, m.limits.position_min,
        m.limits.position_max, m.limits.velocity, m.limits.torque, m.limits.current);
  }
}

int run(int argc, char** argv) {
  const std::string dds_config_note = dds::default_to_installed_config();
  dds::apply_sample_limits();
  CLI::App app{"robstrided: real-time control daemon for RobStride actuators"};
  std::string config_path;
  bool check = false;
  std::string log_level = "info";
  app.add_option("-c,--config", config_path,
                 "Configuration file (the packaged one, every key documented: /etc/robstrided/robstrided.yaml)")
      ->required();
  app.add_flag("--check", check, "Validate the configuration, print each bus's budget, and exit");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")->capture_default_str();
  app.set_version_flag("--version", std::string(kVersion));
  app.footer(
      "Exit status: 0 stopped cleanly (every online motor confirmed stopped; offline ones are warned about); 1 a "
      "configuration or start-up error, said in the log; 2 the command line is wrong; 3 stopped, but some online "
      "motor did not confirm its stop; 4 a thread of the daemon ended by an exception (the log names it and what it "
      "threw), and every motor was stopped as on SIGTERM.");
  static constexpr std::array<robstride::cli_docs::ManPageEntry, 4> kManPageFiles{
      {{"/etc/robstrided/robstrided.yaml", "The configuration the service runs with; every key is documented in it."},
       {"/etc/robstrided/cyclonedds.xml", "The DDS configuration used when CYCLONEDDS_URI is unset (loopback only)."},
       {"/usr/share/robstrided/examples/",
        "Example configurations: sim.yaml (simulated motors), secure.yaml (DDS Security)."},
       {"/usr/share/doc/robstrided/", "The bring-up guide, the safety guide, the DDS interface and DDS Security."}}};
  static constexpr std::array<robstride::cli_docs::ManPageEntry, 4> kManPageExamples{
      {{"robstrided --config /etc/robstrided/robstrided.yaml --check",
        "Check the configuration and each bus's load budget, and exit; no bus is opened."},
       {"robstrided --config /usr/share/robstrided/examples/sim.yaml",
        "Run on simulated motors, no hardware; robstridectl status shows them."},
       {"systemctl enable --now robstrided", "Run as the service, now and at every boot."},
       {"systemctl reload robstrided", "Apply edited limits and timeouts to running motors (SIGHUP)."}}};
  static const robstride::cli_docs::ManPageText kManPage{
      "real-time control daemon for RobStride actuators",
      "Owns one or more SocketCAN buses (or simulated ones), runs a fixed-rate command and feedback "
      "loop for every configured motor within its configured limits, and talks to the rest of the "
      "robot only through Cyclone DDS topics: state, diagnostics and events out; setpoints and admin "
      "requests in. SIGHUP reloads the limits; SIGINT and SIGTERM stop every motor first. Runs as the "
      "systemd service robstrided.service.",
      kManPageFiles, kManPageExamples, "robstridectl(1), robstride-sim(1), robstride-web(1), systemd.service(5)"};
  robstride::cli_docs::add_man_page_flag(app, "robstrided", 8, kVersion, kManPage);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;  // --help and --version are not errors
  }
  const auto level = robstrided::parse_log_level(log_level);
  if (!level) {
    std::cerr << fmt::format(
        "robstrided: --log-level {}: unknown level; use trace, debug, info, warn, error, "
        "critical or off\n",
        log_level);
    return kExitUsage;
  }

  config::DaemonConfig config;
  std::string startup_text;
  try {
    startup_text = config::read_text_file(config_path, "configuration");
    config = config::parse_daemon_config(startup_text, config_path);
  } catch (const config::ConfigError& e) {
    std::cerr << "robstrided: " << e.what() << '\n';
    return 1;
  }
  std::optional<security::Identity> identity;
  if (config.dds.security.enabled) {
    try {
      identity = security::load_identity(config.dds.security.keystore, config.dds.security.identity);
    } catch (const std::exception& e) {
      std::cerr << "robstrided: dds.security: " << e.what() << '\n';
      return 1;
    }
    if (identity->role != dds::Role::daemon) {
      std::cerr << fmt::format(
          "robstrided: dds.security.identity {} has role {}, not daemon; use the identity "
          "robstridectl security init made ({})\n",
          identity->name, dds::role_name(identity->role), security::kDaemonIdentity);
      return 1;
    }
  }
  if (check) {
    print_check(config, config_path);
    fmt::print("\nDDS Security: {}\n",
               identity ? fmt::format("on, identity {} of keystore {}, valid until {} UTC; its six files check out",
                                      identity->name, config.dds.security.keystore, identity->not_after)
                        : std::string("off (every process on the domain may command; docs/security.md)"));
    return 0;
  }

  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const auto log = robstrided::make_logger(*level);
  if (!dds_config_note.empty()) {
    log->info("{}", dds_config_note);
  }
  const dds::CycloneLogRoute cyclone_log([&log](dds::CycloneLogLevel severity, std::string_view line) {
    log->log(severity == dds::CycloneLogLevel::error     ? spdlog::level::err
             : severity == dds::CycloneLogLevel::warning ? spdlog::level::warn
                                                         : spdlog::level::info,
             "{}", line);
  });
  if (identity && identity->days_left() < security::kExpiryWarningDays) {
    log->warn(
        "dds.security: identity {} expires on {} UTC, in {} day(s); after that no client can reach the daemon. "
        "Make a new keystore and deploy it before then (docs/security.md, \"Rotating a key\")",
        identity->name, identity->not_after, identity->days_left());
  }
  for (const auto& problem : core::apply_memory_lock(config.realtime)) {
    log->warn("realtime: {}", problem);
  }
  // A thread that dies logs why and asks for the stop SIGTERM gives: every motor stopped and confirmed.
  std::atomic<bool> thread_died{false};
  const core::ThreadDeathHandler on_thread_death = [&log, &thread_died](std::string_view thread,
                                                                        std::string_view what) {
    thread_died.store(true);
    log->critical("thread {} ended by an exception: {}; stopping every motor, then exiting with code {}", thread, what,
                  kExitThreadDied);
    kill(getpid(), SIGTERM);
  };
  const MonotonicClock clock;
  std::vector<Bus> buses(config.buses.size());
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    if (!open_bus(config.buses[i], config, clock, buses[i])) {
      return 1;
    }
    buses[i].loop = std::make_unique<core::BusLoop>(config.buses[i], *buses[i].port, clock.now_ns());
    buses[i].thread = std::make_unique<core::BusThread>(*buses[i].loop, on_thread_death);
    for (const auto& problem : buses[i].thread->start(config.realtime)) {
      log->warn("realtime: bus {}: {}", config.buses[i].name, problem);
    }
    log_bus_setup(*log, config.buses[i], config.realtime);
  }
  std::size_t motors = 0;
  for (const auto& bus : config.buses) {
    motors += bus.motors.size();
  }
  std::vector<core::BusLoop*> loops;
  std::vector<const core::BusSettings*> settings;
  for (auto& bus : buses) {
    loops.push_back(bus.loop.get());
    settings.push_back(&bus.loop->settings());
  }
  robstrided::FleetStatus fleet(buses.size());
  robstrided::BusMonitor monitor(settings, *log, kStatsPeriodNs, &fleet);
  dds::BridgeSettings bridge_settings;
  bridge_settings.domain = config.dds.domain;
  bridge_settings.topic_prefix = config.dds.topic_prefix;
  bridge_settings.state_rate_hz = state_rate(config);
  bridge_settings.diagnostics_rate_hz = config.dds.diagnostics_rate_hz;
  bridge_settings.on_thread_death = on_thread_death;
  if (identity) {
    bridge_settings.security = identity->files;
  }
  dds::Bridge bridge(bridge_settings, loops, &monitor);
  bridge.start();
  log->info(
      "running {} bus(es), {} motor(s); DDS domain {}, topics {}*, state at {} Hz, DDS Security {}; stop with SIGINT "
      "or SIGTERM",
      buses.size(), motors, config.dds.domain, config.dds.topic_prefix, bridge_settings.state_rate_hz,
      identity ? fmt::format("on as {}", identity->name) : std::string("off"));

  std::vector<robstrided::SupervisedBus> supervised;
  for (auto& bus : buses) {
    const core::BusThread* thread = bus.thread.get();
    supervised.push_back(robstrided::SupervisedBus{
        bus.loop->settings().name, [thread] { return thread->last_step_ns(); }, stall_after_ns(bus.loop->settings())});
  }
  robstrided::SystemdNotifier notifier;
  robstrided::ServiceSupervisor supervisor(std::move(supervised), motors, fleet, notifier, clock.now_ns(),
                                           kReadyWithinNs);
  std::vector<std::vector<robstrided::LiveSettings>> applied;
  for (const auto& bus : config.buses) {
    applied.emplace_back();
    for (const auto& m : bus.motors) {
      applied.back().push_back(robstrided::live_settings(m));
    }
  }
  const auto watchdog = robstrided::systemd_watchdog_ns();
  const std::int64_t tick_ns = watchdog ? std::min(kTickNs, *watchdog / 4) : kTickNs;
  const timespec tick{tick_ns / 1'000'000'000, tick_ns % 1'000'000'000};
  int signal_number = 0;
  core::run_guarded("main", on_thread_death, [&] {
    while (signal_number != SIGINT && signal_number != SIGTERM) {
      core::fault_point("main");
      signal_number = sigtimedwait(&stop_signals, nullptr, &tick);
      if (signal_number == SIGHUP) {
        reload(config_path, startup_text, config, applied, bridge, *log);
      }
      const bool was_ready = supervisor.ready();
      supervisor.tick(clock.now_ns());
      if (!was_ready && supervisor.ready()) {
        log->info("ready: {}", supervisor.status());
      }
    }
  });
  supervisor.stopping();
  monitor.stopping();
  for (auto& bus : buses) {
    bus.thread->request_shutdown();
  }
  std::size_t confirmed = 0;
  std::vector<std::string> offline;
  std::vector<std::string> unconfirmed;
  for (auto& bus : buses) {
    const core::ShutdownReport report = bus.thread->join();
    confirmed += report.confirmed;
    offline.insert(offline.end(), report.offline.begin(), report.offline.end());
    unconfirmed.insert(unconfirmed.end(), report.unconfirmed.begin(), report.unconfirmed.end());
    if (bus.sim) {
      bus.sim->stop();
    }
  }
  bridge.stop();  // after the bus threads: the last events and the final state go out
  if (!offline.empty()) {
    log->warn(
        "signal {}: {} offline when the stop began, not stopped by the daemon (their own canTimeout stops "
        "them if they are powered): {}",
        signal_number, offline.size() == 1 ? "one motor was" : fmt::format("{} motors were", offline.size()),
        fmt::join(offline, ", "));
  }
  if (unconfirmed.empty()) {
    log->info("signal {}: stopped {} of {} motor(s)", signal_number, confirmed, motors);
  } else {
    log->error(
        "signal {}: stopped {} of {} motor(s); online but no stop confirmation from: {}; check them before "
        "anyone goes near",
        signal_number, confirmed, motors, fmt::join(unconfirmed, ", "));
  }
  spdlog::shutdown();
  if (!unconfirmed.empty()) {
    return kExitUnconfirmed;
  }
  return thread_died.load() ? kExitThreadDied : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstrided: " << e.what() << '\n';
    return 1;
  }
}
