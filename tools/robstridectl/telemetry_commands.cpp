// SPDX-License-Identifier: Apache-2.0
#include "telemetry_commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <thread>

#include "exit_codes.hpp"
#include "robstride/client/json.hpp"
#include "robstride/dds/messages.hpp"

namespace robstridectl {

namespace dds = robstride::dds;
using nlohmann::json;
using robstride::client::diagnostics_json;
using robstride::client::utc_time;
using Clock = std::chrono::steady_clock;

namespace {

// After the daemon answered, how long the kept events and the first diagnostics may take to come.
constexpr auto kSettle = std::chrono::milliseconds(500);
constexpr auto kPoll = std::chrono::milliseconds(5);

bool wanted(const std::vector<std::string>& names, const std::string& name) {
  return names.empty() || std::find(names.begin(), names.end(), name) != names.end();
}

// Until the duration ends (follow), or once the settle time has passed (no follow).
bool keep_going(const FollowOptions& follow, Clock::time_point start) {
  const auto elapsed = Clock::now() - start;
  if (!follow.follow) {
    return elapsed < kSettle;
  }
  return follow.duration_s <= 0 || elapsed < std::chrono::duration<double>(follow.duration_s);
}

void print_event(const EventView& e, bool as_json, std::ostream& out) {
  if (as_json) {
    out << robstride::client::event_json(e).dump() << std::endl;
    return;
  }
  out << fmt::format("{} {} {}{}: {}", utc_time(e.wall_ns), e.bus, e.motor.empty() ? "" : e.motor + " ", e.kind,
                     e.message)
      << std::endl;
}

}  // namespace

void print_diagnostics(const dds::msg::BusDiagnostics& d, std::int64_t age_ns, bool as_json, std::ostream& out) {
  const bool stale = age_ns > robstride::client::kStaleDiagnosticsNs;
  if (as_json) {
    json j = diagnostics_json(d);
    j["age_ms"] = static_cast<double>(age_ns) / 1e6;
    j["stale"] = stale;
    out << j.dump() << std::endl;
    return;
  }
  if (stale) {
    out << fmt::format("STALE: this sample of bus {} is {:.1f} s old (is robstrided stopped, hung or overloaded?)\n",
                       dds::text_of(d.bus), static_cast<double>(age_ns) * 1e-9);
  }
  out << fmt::format(
      "bus {} ({}) at {} ({:.1f} s ago): {}, load {:.1f} %, period error p99 {} us max {} us, overruns {}; state age "
      "at publication p50 {} us p99 {} us; frames sent "
      "{} received {} "
      "dropped {} failed {}; error frames {}, decode errors {}, untrusted {}, foreign {}; DDS samples dropped {}\n",
      d.bus, d.can_interface, utc_time(d.wall_ns), static_cast<double>(age_ns) * 1e-9, d.bus_state, d.bus_load * 100.0,
      d.period_error_p99_ns / 1000, d.period_error_max_ns / 1000, d.overruns, d.state_age_p50_ns / 1000,
      d.state_age_p99_ns / 1000, d.frames_sent, d.frames_received, d.frames_dropped, d.send_failed, d.error_frames,
      d.decode_errors, d.untrusted_frames, d.foreign_frames, d.dropped_samples);
  for (std::uint32_t i = 0; i < d.motors._length; ++i) {
    const auto& m = d.motors._buffer[i];
    out << fmt::format(
        "  {:<12} replies {} missed {} timeouts {}; setpoints clamped {} rejected {}; mode switches {}; feedback "
        "age {}; limit hits {}, implausible {}, guard clamped/blocked {}/{}, drifts {}, duplicate windows {}, "
        "stores {}\n",
        m.name, m.replies, m.missed_replies, m.timeouts, m.clamped_setpoints, m.rejected_setpoints, m.mode_switches,
        m.feedback_age_ns < 0 ? std::string("never")
                              : fmt::format("{:.1f} ms", static_cast<double>(m.feedback_age_ns) / 1e6),
        m.position_limit_hits, m.implausible_replies, m.guard_clamped, m.guard_blocked, m.param_drifts,
        m.duplicate_windows, m.stores);
  }
  out << std::flush;
}

int run_events(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
               const FollowOptions& follow, std::ostream& out, std::ostream& err) {
  const auto buses = client.buses();
  if (buses.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  if (!check_known(buses, motors, err)) {
    return kExitMotorError;
  }
  // The kept events come in no promised order across instances: the first batch is sorted.
  std::vector<EventView> kept;
  const auto start = Clock::now();
  while (Clock::now() - start < kSettle) {
    client.take_events([&](const EventView& e) { kept.push_back(e); });
    std::this_thread::sleep_for(kPoll);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.wall_ns < b.wall_ns; });
  for (const auto& e : kept) {
    if (wanted(motors, e.motor)) {
      print_event(e, options.json, out);
    }
  }
  while (follow.follow && keep_going(follow, start)) {
    client.take_events([&](const EventView& e) {
      if (wanted(motors, e.motor)) {
        print_event(e, options.json, out);
      }
    });
    print_warnings(client, err);
    std::this_thread::sleep_for(kPoll);
  }
  return kExitOk;
}

int run_diagnostics(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& buses,
                    const FollowOptions& follow, std::ostream& out, std::ostream& err) {
  const auto running = client.buses();
  if (running.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  std::set<std::string> missing;
  std::vector<std::string> names;
  for (const auto& bus : running) {
    names.push_back(bus.bus);
    if (wanted(buses, bus.bus)) {
      missing.insert(bus.bus);
    }
  }
  for (const auto& bus : buses) {
    if (std::find(names.begin(), names.end(), bus) == names.end()) {
      err << fmt::format("robstridectl: unknown bus '{}'; the daemon has: {}\n", bus, fmt::join(names, ", "));
      return kExitMotorError;
    }
  }
  // Diagnostics come at the daemon's diagnostics_rate_hz: wait for one of every bus asked for.
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(options.timeout_s, 2.0));
  const auto start = Clock::now();
  while ((!missing.empty() && Clock::now() < deadline) || (follow.follow && keep_going(follow, start))) {
    client.take_diagnostics([&](const dds::msg::BusDiagnostics& d) {
      const std::string bus(dds::text_of(d.bus));
      if (!wanted(buses, bus) || (!follow.follow && missing.count(bus) == 0)) {
        return;
      }
      missing.erase(bus);
      print_diagnostics(d, robstride::client::sample_age_ns(d.wall_ns), options.json, out);
    });
    print_warnings(client, err);
    std::this_thread::sleep_for(kPoll);
  }
  if (!missing.empty()) {
    err << fmt::format("robstridectl: no diagnostics from bus(es) {} within {:.3g} s (dds.diagnostics_rate_hz)\n",
                       fmt::join(missing, ", "), std::max(options.timeout_s, 2.0));
    return kExitNoDaemon;
  }
  return kExitOk;
}

}  // namespace robstridectl
