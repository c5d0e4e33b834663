#pragma once

#include <spdlog/logger.h>

#include <cstdint>

#include "logging.hpp"
#include "robstride/core/bus_loop.hpp"

namespace robstrided {

// The non-real-time side of one bus: takes its events, admin results and
// snapshots off the lock-free hand-offs and logs them, rate-limited, with a
// statistics line every `stats_period_ns`.
class BusMonitor {
 public:
  BusMonitor(robstride::core::BusLoop& loop, spdlog::logger& log, std::int64_t stats_period_ns);

  void poll(std::int64_t now_ns);

 private:
  void log_event(const robstride::core::BusEvent& event, std::int64_t now_ns);
  void log_port_event(const robstride::can::BusEvent& event, std::int64_t now_ns);
  void log_result(const robstride::core::AdminResult& result, std::int64_t now_ns);
  void log_stats(const robstride::core::BusSnapshot& snapshot);
  [[nodiscard]] std::string motor_label(std::size_t motor) const;

  robstride::core::BusLoop& loop_;
  spdlog::logger& log_;
  std::int64_t stats_period_ns_;
  std::int64_t next_stats_ns_ = 0;
  LogLimiter limiter_{20.0, 50.0};
};

}  // namespace robstrided
