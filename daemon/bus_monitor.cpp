#include "bus_monitor.hpp"

#include <fmt/format.h>

namespace robstrided {

namespace core = robstride::core;

BusMonitor::BusMonitor(core::BusLoop& loop, spdlog::logger& log, std::int64_t stats_period_ns)
    : loop_(loop), log_(log), stats_period_ns_(stats_period_ns) {}

std::string BusMonitor::motor_label(std::size_t motor) const {
  const auto& m = loop_.settings().motors.at(motor);
  return fmt::format("{} ({}:{})", m.name, loop_.settings().name, m.id);
}

void BusMonitor::poll(std::int64_t now_ns) {
  core::BusEvent event;
  while (loop_.take_event(event)) {
    log_event(event, now_ns);
  }
  robstride::can::BusEvent port_event;
  while (loop_.take_port_event(port_event)) {
    log_port_event(port_event, now_ns);
  }
  core::AdminResult result;
  while (loop_.take_result(result)) {
    log_result(result, now_ns);
  }
  if (next_stats_ns_ == 0) {
    next_stats_ns_ = now_ns + 2 * core::BusLoop::kStatsWindowNs;  // the first line with a whole window in it
  }
  if (loop_.snapshots().update() && now_ns >= next_stats_ns_) {
    next_stats_ns_ = now_ns + stats_period_ns_;
    log_stats(loop_.snapshots().read_slot());
  }
}

void BusMonitor::log_event(const core::BusEvent& e, std::int64_t now_ns) {
  std::uint64_t suppressed = 0;
  if (!limiter_.allow(now_ns, suppressed)) {
    return;
  }
  const bool bad = e.event.to == core::Lifecycle::fault || e.event.to == core::Lifecycle::timeout ||
                   e.event.to == core::Lifecycle::offline || e.event.to == core::Lifecycle::estop ||
                   e.event.reason == core::Reason::mode_switch_failed;
  std::string line = fmt::format("{}: {} -> {} ({}), mode {}", motor_label(e.motor), core::lifecycle_name(e.event.from),
                                 core::lifecycle_name(e.event.to), core::reason_name(e.event.reason),
                                 core::control_mode_name(e.event.mode));
  if (e.event.reason == core::Reason::mode_switch_failed) {
    line += fmt::format("; run_mode read back {}", e.event.run_mode_read);
  }
  if (suppressed > 0) {
    line += fmt::format(" [{} earlier lines suppressed]", suppressed);
  }
  log_.log(bad ? spdlog::level::warn : spdlog::level::info, line);
}

void BusMonitor::log_port_event(const robstride::can::BusEvent& e, std::int64_t now_ns) {
  namespace can = robstride::can;
  std::uint64_t suppressed = 0;
  if (!limiter_.allow(now_ns, suppressed)) {
    return;
  }
  std::string line =
      fmt::format("bus {} ({}): {}", loop_.settings().name, loop_.settings().interface, can::bus_event_name(e.kind));
  if (e.kind == can::BusEventKind::state_changed) {
    line += fmt::format(": {}", can::bus_state_name(static_cast<can::BusState>(e.detail)));
  }
  if (suppressed > 0) {
    line += fmt::format(" [{} earlier lines suppressed]", suppressed);
  }
  const bool recovered = e.kind == can::BusEventKind::restarted || e.kind == can::BusEventKind::interface_up ||
                         e.kind == can::BusEventKind::reopened ||
                         (e.kind == can::BusEventKind::state_changed &&
                          static_cast<can::BusState>(e.detail) == can::BusState::error_active);
  log_.log(recovered ? spdlog::level::info : spdlog::level::warn, line);
}

void BusMonitor::log_result(const core::AdminResult& r, std::int64_t now_ns) {
  if (r.status == core::AdminStatus::progress && r.detail != core::AdminDetail::config_drift) {
    return;  // scan progress is for the client that asked
  }
  std::uint64_t suppressed = 0;
  if (!limiter_.allow(now_ns, suppressed)) {
    return;
  }
  const std::string name = r.op == core::AdminOp::scan ? loop_.settings().name : motor_label(r.motor);
  std::string line = core::describe(r, name);
  if (suppressed > 0) {
    line += fmt::format(" [{} earlier lines suppressed]", suppressed);
  }
  const bool failed = r.status != core::AdminStatus::ok && r.status != core::AdminStatus::progress;
  log_.log(failed ? spdlog::level::err
                  : (r.detail == core::AdminDetail::config_drift ? spdlog::level::warn : spdlog::level::info),
           line);
}

void BusMonitor::log_stats(const core::BusSnapshot& s) {
  std::size_t online = 0;
  std::size_t enabled = 0;
  std::size_t faulted = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    online += s.motors[i].lifecycle != core::Lifecycle::offline ? 1U : 0U;
    enabled += s.motors[i].lifecycle == core::Lifecycle::enabled ? 1U : 0U;
    faulted += s.motors[i].lifecycle == core::Lifecycle::fault ? 1U : 0U;
  }
  const auto& st = s.stats;
  log_.info(
      "bus {}: {}/{} online, {} enabled, {} faulted; load {:.1f} %; period error min/avg/p99/max "
      "{}/{}/{}/{} us; overruns {}; frames sent {} received {} dropped {} failed {}; {}, {} error frames",
      loop_.settings().name, online, s.count, enabled, faulted, st.bus_load * 100.0, st.lateness.min_ns / 1000,
      st.lateness.avg_ns / 1000, st.lateness.p99_ns / 1000, st.lateness.max_ns / 1000, st.overruns, st.frames_sent,
      st.frames_received, st.send_queue_full, st.send_failed, robstride::can::bus_state_name(st.bus_state),
      st.error_frames);
}

}  // namespace robstrided
