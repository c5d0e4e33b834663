// robstrided: wires the libraries together. Parses the configuration, opens
// each bus (SocketCAN with its lock, or an in-process simulated bus), runs one
// bus thread per bus, and on SIGINT/SIGTERM stops every motor and exits.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "robstride/can/bus_lock.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/config/daemon_config.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/sim/sim_bus.hpp"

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

void print_check(const config::DaemonConfig& config, const std::string& path) {
  fmt::print("{}: valid; {} bus(es)\n", path, config.buses.size());
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    const auto& bus = config.buses[i];
    fmt::print("\nbus {} on {} (host id 0x{:02X}), {} motor(s):\n", bus.name, bus.interface, bus.host_id,
               bus.motors.size());
    for (const auto& m : bus.motors) {
      fmt::print("  {:<16} id {:>3}  {:<9} {:>6.0f} Hz  mode {:<8} timeout {} ms -> {}{}\n", m.name, m.id,
                 protocol::model_name(m.spec.model), m.rate_hz, core::control_mode_name(m.mode), m.command_timeout_ms,
                 core::timeout_action_name(m.on_timeout), m.enable_on_start ? "  enabled at start" : "");
    }
    fmt::print("{}\n", config.budgets[i].arithmetic);
  }
}

std::vector<can::CanFilter> reply_filters(const core::BusSettings& bus) {
  std::vector<can::CanFilter> filters;
  for (const auto& m : bus.motors) {
    filters.push_back(can::CanFilter{static_cast<std::uint32_t>(m.id) << 8, 0xFF00, true});
  }
  return filters;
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
  options.filters = reply_filters(settings);
  options.bitrate = settings.bitrate;
  auto port = can::SocketCanPort::open(settings.interface, options);
  if (!port.ok()) {
    std::cerr << "robstrided: bus " << settings.name << ": " << port.error().message << '\n';
    return false;
  }
  bus.port = std::move(port).value();
  return true;
}

int run(int argc, char** argv) {
  CLI::App app{"robstrided: real-time control daemon for RobStride actuators"};
  std::string config_path;
  bool check = false;
  app.add_option("-c,--config", config_path, "Configuration file (see config/robstrided.yaml)")->required();
  app.add_flag("--check", check, "Validate the configuration, print each bus's budget, and exit");
  CLI11_PARSE(app, argc, argv);

  config::DaemonConfig config;
  try {
    config = config::load_daemon_config(config_path);
  } catch (const config::ConfigError& e) {
    std::cerr << "robstrided: " << e.what() << '\n';
    return 1;
  }
  if (check) {
    print_check(config, config_path);
    return 0;
  }

  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const MonotonicClock clock;
  std::vector<Bus> buses(config.buses.size());
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    if (!open_bus(config.buses[i], config, clock, buses[i])) {
      return 1;
    }
    buses[i].loop = std::make_unique<core::BusLoop>(config.buses[i], *buses[i].port, clock.now_ns());
    buses[i].thread = std::make_unique<core::BusThread>(*buses[i].loop);
    buses[i].thread->start();
  }
  std::size_t motors = 0;
  for (const auto& bus : config.buses) {
    motors += bus.motors.size();
  }
  std::cout << fmt::format("robstrided: running {} bus(es), {} motor(s); stop with SIGINT or SIGTERM", buses.size(),
                           motors)
            << std::endl;

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  for (auto& bus : buses) {
    bus.thread->request_shutdown();
  }
  std::size_t confirmed = 0;
  std::vector<std::string> unconfirmed;
  for (auto& bus : buses) {
    const core::ShutdownReport report = bus.thread->join();
    confirmed += report.confirmed;
    unconfirmed.insert(unconfirmed.end(), report.unconfirmed.begin(), report.unconfirmed.end());
    if (bus.sim) {
      bus.sim->stop();
    }
  }
  std::cout << fmt::format("robstrided: signal {}: stopped {} of {} motor(s)", signal_number, confirmed, motors);
  if (!unconfirmed.empty()) {
    std::cout << fmt::format("; no stop confirmation from: {}", fmt::join(unconfirmed, ", "));
  }
  std::cout << std::endl;
  return unconfirmed.empty() ? 0 : 3;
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
