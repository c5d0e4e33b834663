// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <exception>
#include <functional>
#include <string_view>

namespace robstride::core {

// What a thread does with an exception that would otherwise end the process unannounced
// (std::terminate: no log line, no confirmed stop): it names itself and what it caught, and the
// handler asks for the daemon's confirmed stop. Called on the dying thread.
using ThreadDeathHandler = std::function<void(std::string_view thread, std::string_view what)>;

namespace detail {
inline void report_death(const ThreadDeathHandler& on_death, std::string_view thread, const char* what) noexcept {
  if (!on_death) {
    return;
  }
  try {
    on_death(thread, what != nullptr && *what != '\0' ? what : "(no message)");
  } catch (...) {  // NOLINT(bugprone-empty-catch): the thread is ending; nothing is left to tell
  }
}
}  // namespace detail

// Runs a thread's body; whatever escapes it goes to `on_death` instead of std::terminate.
template <typename Body>
void run_guarded(std::string_view thread, const ThreadDeathHandler& on_death, Body&& body) noexcept {
  try {
    std::forward<Body>(body)();
  } catch (const std::exception& e) {
    detail::report_death(on_death, thread, e.what());
  } catch (...) {
    detail::report_death(on_death, thread, "an exception that is not a std::exception");
  }
}

// A place where a test build makes thread `thread` throw (tests/daemon/fault_injection.cpp
// links a definition that does). The libraries' own definition does nothing, and it is the only
// one a release build has.
void fault_point(std::string_view thread);

}  // namespace robstride::core
