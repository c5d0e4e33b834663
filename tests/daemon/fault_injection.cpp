// SPDX-License-Identifier: Apache-2.0
// The test build's fault points (robstride/core/thread_death.hpp): the thread named by
// ROBSTRIDE_FAULT_THREAD throws once, at its first fault point after the file named by
// ROBSTRIDE_FAULT_TRIGGER exists. Linked only into robstrided_fault_injection, never the daemon.
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "robstride/core/thread_death.hpp"

namespace robstride::core {

void fault_point(std::string_view thread) {
  static const char* const wanted = std::getenv("ROBSTRIDE_FAULT_THREAD");    // NOLINT(concurrency-mt-unsafe)
  static const char* const trigger = std::getenv("ROBSTRIDE_FAULT_TRIGGER");  // NOLINT(concurrency-mt-unsafe)
  static std::atomic<bool> thrown{false};
  if (wanted == nullptr || trigger == nullptr || thread != wanted || thrown.load() || access(trigger, F_OK) != 0) {
    return;
  }
  if (!thrown.exchange(true)) {
    throw std::runtime_error("injected by the test in " + std::string(thread));
  }
}

}  // namespace robstride::core
