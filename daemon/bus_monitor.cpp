// SPDX-License-Identifier: Apache-2.0
#include "bus_monitor.hpp"

#include "robstride/clock/clock.hpp"

#include <fmt/format.h>

#include <bit>

namespace robstrided {

namespace core = robstride::core;
namespace can = robstride::can;

BusMonitor::BusMonitor(std::vector<const core::BusSettings*> buses, spdlog::logger& log, std::int64_t stats_period_ns,
                       FleetStatus* fleet)
    : buses_(std::move(buses)),
      log_(log),
      stats_period_ns_(stats_period_ns),
      next_stats_ns_(buses_.size(), 0),
      fleet_(fleet),
      offline_(buses_.size()),
      overruns_(buses_.size()) {
  flaps_.reserve(buses_.size());
  for (std::size_t bus = 0; bus < buses_.size(); ++bus) {
    flaps_.emplace_back(core::kMaxMotorsPerBus);  // the settings' motors may be filled in later
  }
}

std::uint64_t BusMonitor::recent_overruns(std::size_t bus) const {
  const Overruns& o = overruns_.at(bus);
  return o.now - o.earlier;
}

std::string BusMonitor::offline_cause(std::size_t bus, std::uint64_t overruns) const {
  const core::BusSettings& settings = *buses_.at(bus);
  if (overruns > 0) {
    return fmt::format(
        "the bus thread overran {} schedule periods meanwhile: the host is too busy to run this bus on time, which "
        "makes motors look offline; that is the likely cause, not the adapter or the wiring (give robstrided its "
        "CPU: realtime.priority and realtime.cpus in the configuration, a quieter host)",
        overruns);
  }
  if (settings.interface == "sim") {
    return "on this simulated bus that means the host was too busy to run the simulator (the statistics line's "
           "period error shows how late the bus thread ran)";
  }
  return fmt::format(
      "look at what they share: the CAN adapter, the bus wiring and termination, the motors' common power "
      "(robstridectl bus-check {})",
      settings.interface);
}

void BusMonitor::flush_flaps(std::size_t bus, std::int64_t now_ns) {
  for (const FlapWatch::Summary& f : flaps_.at(bus).ended(now_ns, overruns_.at(bus).now)) {
    const std::string cause =
        f.overruns > 0 || buses_[bus]->interface == "sim"
            ? offline_cause(bus, f.overruns)
            : fmt::format(
                  "a motor that comes and goes: its connector, the bus wiring and termination, its power "
                  "(robstridectl bus-check {})",
                  buses_[bus]->interface);
    log_.warn("{}: {} offline/online changes within {} s ({} of those lines held back); {}", motor_label(bus, f.motor),
              f.changes, f.window_ns / 1'000'000'000, f.held_back, cause);
  }
}

std::string BusMonitor::motor_label(std::size_t bus, std::size_t motor) const {
  const auto& m = buses_.at(bus)->motors.at(motor);
  const auto moved = moved_ids_.find({bus, motor});
  return fmt::format("{} ({}:{})", m.name, buses_[bus]->name, moved == moved_ids_.end() ? m.id : moved->second);
}

void BusMonitor::log_limited(spdlog::level::level_enum level, std::string line) {
  std::uint64_t held_back = 0;
  if (!limiter_.allow(robstride::MonotonicClock().now_ns(), held_back)) {
    return;
  }
  if (held_back > 0) {
    line += fmt::format(" [{} earlier lines held back]", held_back);
  }
  log_.log(level, line);
}

void BusMonitor::track_offline(std::size_t bus, const core::BusMotorEvent& e) {
  OfflineStreak& streak = offline_.at(bus);
  const std::uint64_t bit = std::uint64_t{1} << e.motor;
  if (e.event.from == core::Lifecycle::offline && e.event.to != core::Lifecycle::offline) {
    streak.motors &= ~bit;
    streak.said = streak.said && streak.motors != 0;
    return;
  }
  if (e.event.to != core::Lifecycle::offline || (streak.motors & bit) != 0) {
    return;
  }
  if (streak.motors == 0) {
    streak.first_ns = e.event.time_ns;
  }
  streak.motors |= bit;
  const core::BusSettings& settings = *buses_[bus];
  const std::size_t count = settings.motors.size();
  if (streak.said || count < 2 || static_cast<std::size_t>(std::popcount(streak.motors)) != count ||
      e.event.time_ns - streak.first_ns > kTogetherNs) {
    return;
  }
  streak.said = true;
  const std::string cause = offline_cause(bus, recent_overruns(bus));
  log_.log(spdlog::level::warn,
           fmt::format("bus {} ({}): all {} motors went offline within {} ms of each other: one cause, not {} "
                       "motors; {}",
                       settings.name, settings.interface, count, (e.event.time_ns - streak.first_ns) / 1'000'000, count,
                       cause));
}

void BusMonitor::on_event(std::size_t bus, const core::BusMotorEvent& e) {
  track_offline(bus, e);
  flush_flaps(bus, e.event.time_ns);
  const bool comes_or_goes = e.event.to == core::Lifecycle::offline || e.event.from == core::Lifecycle::offline;
  if (comes_or_goes && !flaps_.at(bus).on_change(e.motor, e.event.time_ns, overruns_.at(bus).now)) {
    return;  // held back: said once, summed up, when its window ends
  }
  const bool bad = e.event.to == core::Lifecycle::fault || e.event.to == core::Lifecycle::timeout ||
                   e.event.to == core::Lifecycle::offline || e.event.to == core::Lifecycle::estop ||
                   e.event.reason == core::Reason::mode_switch_failed ||
                   e.event.reason == core::Reason::position_limit || e.event.reason == core::Reason::param_drift ||
                   e.event.reason == core::Reason::duplicate_id || e.event.reason == core::Reason::wrong_protocol;
  std::string line = fmt::format("{}: {}, mode {}", motor_label(bus, e.motor), core::describe(e.event),
                                 core::control_mode_name(e.event.mode));
  if (stopping_.load(std::memory_order_relaxed) && e.event.reason == core::Reason::estop) {
    log_.debug("stopping: {}", line);  // expected of every motor: not a warning, and not rate-limited
    return;
  }
  log_limited(bad ? spdlog::level::warn : spdlog::level::info, std::move(line));
}

void BusMonitor::on_port_event(std::size_t bus, const can::BusEvent& e) {
  std::string line =
      fmt::format("bus {} ({}): {}", buses_.at(bus)->name, buses_[bus]->interface, can::describe_bus_event(e));
  const bool recovered = e.kind == can::BusEventKind::restarted || e.kind == can::BusEventKind::interface_up ||
                         e.kind == can::BusEventKind::reopened ||
                         (e.kind == can::BusEventKind::state_changed &&
                          static_cast<can::BusState>(e.detail) == can::BusState::error_active);
  log_limited(recovered ? spdlog::level::info : spdlog::level::warn, std::move(line));
}

void BusMonitor::on_result(std::size_t bus, const core::AdminResult& r) {
  if (r.status == core::AdminStatus::progress && r.detail != core::AdminDetail::config_drift) {
    return;  // scan progress is for the client that asked
  }
  const std::string name = r.op == core::AdminOp::scan ? buses_.at(bus)->name : motor_label(bus, r.motor);
  // A request the daemon refused (bad input, busy) is the client's to fix: a warning. An error is
  // an operation that was tried and failed on the motor.
  const bool failed = r.status == core::AdminStatus::timeout || r.status == core::AdminStatus::motor_error;
  const bool refused = r.status == core::AdminStatus::rejected || r.status == core::AdminStatus::busy;
  const auto level =
      failed ? spdlog::level::err
             : (refused || r.detail == core::AdminDetail::config_drift ? spdlog::level::warn : spdlog::level::info);
  log_limited(level, core::describe(r, name));
  if (r.op == core::AdminOp::set_id && r.status == core::AdminStatus::ok) {
    moved_ids_[{bus, r.motor}] = r.new_id;
  }
}

void BusMonitor::on_refused(const std::string& what) { log_limited(spdlog::level::warn, what); }

// Every one, not rate-limited: the trail is only worth having whole (requests are bounded per writer).
void BusMonitor::on_audit(const std::string& what) { log_.info("audit: {}", what); }

void BusMonitor::on_snapshot(std::size_t bus, const core::BusSnapshot& s) {
  Overruns& o = overruns_.at(bus);
  o.now = s.stats.overruns;
  if (s.time_ns - o.rolled_ns >= kOverrunsWindowNs) {
    o.earlier = o.at_roll;
    o.at_roll = o.now;
    o.rolled_ns = s.time_ns;
  }
  flush_flaps(bus, s.time_ns);
  const BusCounts counts = count_motors(s);
  if (fleet_ != nullptr) {
    fleet_->update(bus, counts);
  }
  const std::int64_t now = robstride::MonotonicClock().now_ns();
  if (next_stats_ns_.at(bus) == 0) {
    next_stats_ns_[bus] = now + 2 * core::BusLoop::kStatsWindowNs;  // the first line with a whole window in it
  }
  if (now < next_stats_ns_[bus]) {
    return;
  }
  next_stats_ns_[bus] = now + stats_period_ns_;
  const auto& st = s.stats;
  log_.info(
      "bus {}: {}/{} online, {} enabled, {} faulted; load {:.1f} %; period error min/avg/p99/max "
      "{}/{}/{}/{} us; overruns {}; frames sent {} received {} dropped {} failed {}; {}, {} error frames",
      buses_[bus]->name, counts.online, counts.motors, counts.enabled, counts.faulted, st.bus_load * 100.0,
      st.lateness.min_ns / 1000, st.lateness.avg_ns / 1000, st.lateness.p99_ns / 1000, st.lateness.max_ns / 1000,
      st.overruns, st.frames_sent, st.frames_received, st.send_queue_full, st.send_failed,
      can::bus_state_name(st.bus_state), st.error_frames);
}

}  // namespace robstrided
