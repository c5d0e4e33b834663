// SPDX-License-Identifier: Apache-2.0
#include "buses.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <utility>

#include "robstride/can/open_port.hpp"
#include "robstride/core/realtime.hpp"
#include "robstride/core/reply_filters.hpp"

namespace robstrided {

using namespace robstride;

namespace {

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
  can::PortOptions options;
  options.filters = core::reply_filters(settings);
  options.bitrate = settings.bitrate;
  options.serial_baud = settings.serial_baud;
  auto port = can::open_port(settings.interface, options);
  if (!port.ok()) {
    std::cerr << "robstrided: bus " << settings.name << ": " << port.error().message << '\n';
    return false;
  }
  bus.port = std::move(port).value();
  return true;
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

}  // namespace

std::optional<std::vector<Bus>> start_buses(const config::DaemonConfig& config, const Clock& clock,
                                            const core::ThreadDeathHandler& on_thread_death, spdlog::logger& log) {
  std::vector<Bus> buses(config.buses.size());
  std::vector<core::BusSettings> staggered = config.buses;
  core::stagger_buses(staggered);
  for (std::size_t i = 0; i < config.buses.size(); ++i) {
    if (!open_bus(config.buses[i], config, clock, buses[i])) {
      return std::nullopt;
    }
    buses[i].loop = std::make_unique<core::BusLoop>(staggered[i], *buses[i].port, clock.now_ns());
    buses[i].thread = std::make_unique<core::BusThread>(*buses[i].loop, on_thread_death);
    for (const auto& problem : buses[i].thread->start(config.realtime)) {
      log.warn("realtime: bus {}: {}", config.buses[i].name, problem);
    }
    log_bus_setup(log, config.buses[i], config.realtime);
  }
  return buses;
}

StopOutcome stop_buses(std::vector<Bus>& buses) {
  for (auto& bus : buses) {
    bus.thread->request_shutdown();
  }
  StopOutcome outcome;
  for (auto& bus : buses) {
    const core::ShutdownReport report = bus.thread->join();
    outcome.confirmed += report.confirmed;
    outcome.offline.insert(outcome.offline.end(), report.offline.begin(), report.offline.end());
    outcome.unconfirmed.insert(outcome.unconfirmed.end(), report.unconfirmed.begin(), report.unconfirmed.end());
    if (bus.sim) {
      bus.sim->stop();
    }
  }
  return outcome;
}

std::int64_t stall_after_ns(const core::BusSettings& bus) {
  double slowest_hz = 1000;
  for (const auto& m : bus.motors) {
    slowest_hz = std::min(slowest_hz, core::clock_rate_hz(m));
  }
  return std::max<std::int64_t>(500'000'000, static_cast<std::int64_t>(10e9 / slowest_hz));
}

}  // namespace robstrided
