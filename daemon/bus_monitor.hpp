// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <spdlog/logger.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "flap_watch.hpp"
#include "fleet_status.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/rt/rate_limiter.hpp"

namespace robstrided {

// The daemon's log of what the buses report, as the DDS bridge hands it on:
// state changes, admin results, port events, refused client input, and a
// statistics line per bus every `stats_period_ns`. Rate-limited: at most 20
// lines a second, with the number held back said on the next line; a motor that keeps going
// offline and coming back is a few lines and one summary per window (FlapWatch), naming the
// bus thread's overruns when there were some. The bridge calls it from its publisher thread only.
class BusMonitor : public robstride::dds::BusObserver {
 public:
  // `fleet`, when given, gets each bus's motor counts from every snapshot.
  BusMonitor(std::vector<const robstride::core::BusSettings*> buses, spdlog::logger& log, std::int64_t stats_period_ns,
             FleetStatus* fleet = nullptr);

  void on_event(std::size_t bus, const robstride::core::BusMotorEvent& event) override;
  void on_port_event(std::size_t bus, const robstride::can::BusEvent& event) override;
  void on_result(std::size_t bus, const robstride::core::AdminResult& result) override;
  void on_snapshot(std::size_t bus, const robstride::core::BusSnapshot& snapshot) override;
  void on_refused(const std::string& what) override;
  void on_audit(const std::string& what) override;
  // Any thread: the daemon is stopping. Each motor's e-stop on the way out is then a debug line;
  // the stop's summary says how many stopped.
  void stopping() noexcept { stopping_.store(true, std::memory_order_relaxed); }

 private:
  void log_limited(spdlog::level::level_enum level, std::string line);
  [[nodiscard]] std::string motor_label(std::size_t bus, std::size_t motor) const;
  // Says once when every motor of a bus went offline within kTogetherNs: what they share failed.
  void track_offline(std::size_t bus, const robstride::core::BusMotorEvent& event);
  // One line per flapping motor whose window has ended by `now_ns` (FlapWatch).
  void flush_flaps(std::size_t bus, std::int64_t now_ns);
  // What to look at when motors of `bus` go offline: host overruns when there were some lately,
  // else what the motors share.
  [[nodiscard]] std::string offline_cause(std::size_t bus, std::uint64_t overruns) const;
  // The bus thread's overruns over the last one to two seconds.
  [[nodiscard]] std::uint64_t recent_overruns(std::size_t bus) const;

  // Every motor of a bus offline within this of the first: one cause, not one per motor.
  static constexpr std::int64_t kTogetherNs = 500'000'000;
  // Overruns this recent are taken as a cause of motors going offline now.
  static constexpr std::int64_t kOverrunsWindowNs = 1'000'000'000;
  struct Overruns {
    std::uint64_t now = 0;      // the newest snapshot's count
    std::uint64_t at_roll = 0;  // the count at `rolled_ns`, at most a second ago
    std::uint64_t earlier = 0;  // the count at the roll before: one to two seconds ago
    std::int64_t rolled_ns = 0;
  };
  struct OfflineStreak {
    std::uint64_t motors = 0;  // bit per motor now offline
    std::int64_t first_ns = 0;
    bool said = false;
  };

  std::vector<const robstride::core::BusSettings*> buses_;
  spdlog::logger& log_;
  std::int64_t stats_period_ns_;
  std::vector<std::int64_t> next_stats_ns_;
  FleetStatus* fleet_;
  std::vector<OfflineStreak> offline_;
  std::map<std::pair<std::size_t, std::size_t>, std::uint8_t> moved_ids_;  // (bus, motor): where a set-id moved it
  std::vector<FlapWatch> flaps_;
  std::vector<Overruns> overruns_;
  robstride::rt::RateLimiter limiter_{20.0, 50.0};
  std::atomic<bool> stopping_{false};
};

}  // namespace robstrided
