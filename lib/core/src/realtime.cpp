// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/realtime.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <system_error>

namespace robstride::core {

namespace {

std::string privilege_hint(int error) {
  if (error == EPERM) {
    return "; run as root, or grant CAP_SYS_NICE / LimitRTPRIO= (CAP_IPC_LOCK / LimitMEMLOCK= for lock_memory)";
  }
  return {};
}

}  // namespace

std::vector<std::string> apply_thread_realtime(std::thread& thread, const RealtimeSettings& settings) {
  std::vector<std::string> problems;
  if (settings.priority > 0) {
    sched_param param{};
    param.sched_priority = settings.priority;
    const int error = pthread_setschedparam(thread.native_handle(), SCHED_FIFO, &param);
    if (error != 0) {
      problems.push_back(fmt::format("SCHED_FIFO priority {} refused ({}){}; running with normal scheduling",
                                     settings.priority, std::error_code(error, std::generic_category()).message(),
                                     privilege_hint(error)));
    }
  }
  if (!settings.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int cpu : settings.cpus) {
      CPU_SET(static_cast<unsigned>(cpu), &set);
    }
    const int error = pthread_setaffinity_np(thread.native_handle(), sizeof(set), &set);
    if (error != 0) {
      problems.push_back(fmt::format("CPU affinity [{}] refused ({}); running on every CPU",
                                     fmt::join(settings.cpus, ", "),
                                     std::error_code(error, std::generic_category()).message()));
    }
  }
  return problems;
}

std::vector<std::string> apply_memory_lock(const RealtimeSettings& settings) {
  if (!settings.lock_memory || mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    return {};
  }
  const int error = errno;
  return {fmt::format("mlockall refused ({}){}; memory may be paged out",
                      std::error_code(error, std::generic_category()).message(), privilege_hint(error))};
}

}  // namespace robstride::core
