// SPDX-License-Identifier: Apache-2.0
#include "service_supervisor.hpp"

#include <fmt/format.h>

namespace robstrided {

ServiceSupervisor::ServiceSupervisor(std::vector<SupervisedBus> buses, std::size_t motors, const FleetStatus& fleet,
                                     ServiceNotifier& notifier, std::int64_t start_ns, std::int64_t ready_within_ns)
    : buses_(std::move(buses)),
      motors_(motors),
      fleet_(fleet),
      notifier_(notifier),
      start_ns_(start_ns),
      ready_within_ns_(ready_within_ns) {}

std::vector<std::string> ServiceSupervisor::stalled(std::int64_t now_ns) const {
  std::vector<std::string> out;
  for (const auto& bus : buses_) {
    const std::int64_t last = bus.last_step_ns();
    const std::int64_t silent_ns = now_ns - (last == 0 ? start_ns_ : last);
    if (silent_ns > bus.stall_after_ns) {
      out.push_back(fmt::format("{} ({} ms)", bus.name, silent_ns / 1'000'000));
    }
  }
  return out;
}

std::string ServiceSupervisor::summary(const std::vector<BusCounts>& counts) const {
  BusCounts all;
  for (const auto& c : counts) {
    all.online += c.online;
    all.configured += c.configured;
    all.enabled += c.enabled;
    all.faulted += c.faulted;
  }
  return fmt::format("{} bus(es), {}/{} motor(s) online, {} configured, {} enabled, {} faulted", buses_.size(),
                     all.online, motors_, all.configured, all.enabled, all.faulted);
}

void ServiceSupervisor::tick(std::int64_t now_ns) {
  const auto stuck = stalled(now_ns);
  const auto counts = fleet_.read();
  std::size_t configured = 0;
  for (const auto& c : counts) {
    configured += c.configured;
  }
  const std::string line =
      stuck.empty()
          ? summary(counts)
          : fmt::format("bus thread stalled, no loop step for: {}; watchdog pings stopped", fmt::join(stuck, ", "));
  if (!ready_ && stuck.empty() && (configured == motors_ || now_ns - start_ns_ >= ready_within_ns_)) {
    ready_ = true;
    status_ = line;
    notifier_.notify("READY=1\nSTATUS=" + line);
  } else if (line != status_) {
    status_ = line;
    notifier_.notify("STATUS=" + line);
  }
  if (stuck.empty()) {
    notifier_.notify("WATCHDOG=1");
  }
}

void ServiceSupervisor::stopping() { notifier_.notify("STOPPING=1\nSTATUS=stopping every motor"); }

}  // namespace robstrided
