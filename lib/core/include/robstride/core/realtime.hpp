// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <thread>
#include <vector>

#include "robstride/core/settings.hpp"

namespace robstride::core {

// Applies the SCHED_FIFO priority and CPU affinity of `settings` to `thread`.
// Each setting that cannot be applied (no privilege, no such CPU) is left as
// it was and explained in one returned line, so the daemon can warn and run on.
std::vector<std::string> apply_thread_realtime(std::thread& thread, const RealtimeSettings& settings);

// mlockall(MCL_CURRENT | MCL_FUTURE) when asked; an explanation when refused.
std::vector<std::string> apply_memory_lock(const RealtimeSettings& settings);

}  // namespace robstride::core
