// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/core/thread_death.hpp"

namespace robstride::core {

struct ShutdownReport {
  std::size_t motors = 0;
  std::size_t confirmed = 0;             // answered in reset mode after the stop
  std::vector<std::string> offline;      // offline when the stop began: nobody to tell (their canTimeout stops them)
  std::vector<std::string> unconfirmed;  // online, yet no answer in reset mode in time: a stop that may have failed
};

// Runs one BusLoop on its own thread ("bus:NAME"), paced with absolute monotonic sleeps.
// Shutdown stops every motor (type 4 in each slot) and waits, up to
// `stop_timeout_ns`, for each to answer in reset mode. An exception out of the
// loop goes to `on_death`, and the thread then stops every motor the same way.
class BusThread {
 public:
  // Port wake-ups that bring only frames nobody on the bus is configured for (another node's
  // flood), after which the thread leaves the port until its next due time.
  static constexpr int kIgnoredWakeupsPerSlot = 4;

  explicit BusThread(BusLoop& loop, ThreadDeathHandler on_death = {}, std::int64_t stop_timeout_ns = 500'000'000);
  ~BusThread();
  BusThread(const BusThread&) = delete;
  BusThread& operator=(const BusThread&) = delete;
  BusThread(BusThread&&) = delete;
  BusThread& operator=(BusThread&&) = delete;

  // Starts the loop's thread with `realtime` applied to it; returns what of
  // `realtime` could not be applied (the thread runs on regardless).
  std::vector<std::string> start(const RealtimeSettings& realtime = {});
  // Asks the thread to stop every motor and end; join() waits and reports.
  void request_shutdown() noexcept {
    shutdown_.store(true, std::memory_order_release);
    loop_.wake_signal().raise();
  }
  ShutdownReport join();

  // Monotonic time the loop last finished a step, 0 before the first: a supervisor
  // on another thread tells a stuck loop from a live one by it.
  [[nodiscard]] std::int64_t last_step_ns() const noexcept { return last_step_ns_.load(std::memory_order_relaxed); }
  // CPU time the loop's thread has used so far (0 when it is not running): for benchmarks.
  [[nodiscard]] std::int64_t cpu_time_ns() noexcept;

 private:
  struct StopProgress {
    std::int64_t started_ns = 0;  // when the stop began; 0: not yet
    std::uint64_t offline = 0;    // bit per motor offline when it began
    bool done = false;            // every motor confirmed, or the stop timed out
  };
  void run() noexcept;
  // Steps the loop until a shutdown's stop is done; `fault_points`: the test builds' injection points.
  void drive(const MonotonicClock& clock, StopProgress& stop, bool fault_points);

  BusLoop& loop_;
  std::int64_t stop_timeout_ns_;
  std::atomic<bool> shutdown_{false};
  std::atomic<std::int64_t> last_step_ns_{0};
  std::string name_;
  ThreadDeathHandler on_death_;
  std::thread thread_;
  ShutdownReport report_;
};

}  // namespace robstride::core
