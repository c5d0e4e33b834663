// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robstride/can/bus_lock.hpp"
#include "robstride/can/port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/config/daemon_config.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/core/thread_death.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace robstrided {

// Everything one bus needs, kept alive together.
struct Bus {
  std::unique_ptr<robstride::sim::SimBus> sim;
  std::optional<robstride::can::BusLock> lock;
  std::unique_ptr<robstride::can::Port> port;
  std::unique_ptr<robstride::core::BusLoop> loop;
  std::unique_ptr<robstride::core::BusThread> thread;
};

// Opens every configured bus (SocketCAN with its lock, or an in-process simulated bus) and
// starts its bus thread. A bus that cannot open is said on stderr and nothing is returned (the
// buses opened so far stop as they go out of scope).
std::optional<std::vector<Bus>> start_buses(const robstride::config::DaemonConfig& config,
                                            const robstride::Clock& clock,
                                            const robstride::core::ThreadDeathHandler& on_thread_death,
                                            spdlog::logger& log);

// How the stop went, over every bus.
struct StopOutcome {
  std::size_t confirmed = 0;
  std::vector<std::string> offline;      // offline when the stop began: their own canTimeout stops them
  std::vector<std::string> unconfirmed;  // online, but no confirmation of the stop
};

// Asks every bus thread to stop its motors, then waits for each (bounded) and stops the sim buses.
StopOutcome stop_buses(std::vector<Bus>& buses);

// A bus thread counts as stalled after ten of its slowest motor's periods without a step (at least 0.5 s).
std::int64_t stall_after_ns(const robstride::core::BusSettings& bus);

}  // namespace robstrided
