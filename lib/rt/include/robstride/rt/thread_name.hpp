// SPDX-License-Identifier: Apache-2.0
#pragma once

// Names a thread for top -H, perf and gdb ("bus:left_leg", "dds-intake"). Called by the thread
// that started it, so the named thread itself allocates nothing for it.

#include <pthread.h>

#include <string>
#include <string_view>
#include <thread>

namespace robstride::rt {

// Linux keeps 15 characters of a thread's name; longer names are cut to them.
inline void name_thread(std::thread& thread, std::string_view name) {
  constexpr std::size_t kMaxName = 15;
  const std::string cut(name.substr(0, kMaxName));
  pthread_setname_np(thread.native_handle(), cut.c_str());
}

}  // namespace robstride::rt
