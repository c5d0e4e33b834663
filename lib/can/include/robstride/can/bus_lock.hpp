// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sys/types.h>
#include <optional>
#include <string>
#include <string_view>

#include "robstride/protocol/result.hpp"

namespace robstride::can {

struct LockOwner {
  pid_t pid = 0;
  std::string program;
};

// Exclusive ownership of one CAN interface or serial adapter: an flock()ed file
// /run/robstrided/<bus_lock_key>.lock (directory 0750, file 0640: only root and the
// service user can take it) holding the owner's PID and name. The kernel drops
// the lock when the owner exits, however it exits, so a stale file never
// blocks anyone; who holds it is read from /proc/locks, not from the file.
class BusLock {
 public:
  // /run/robstrided (the unit's RuntimeDirectory). ROBSTRIDE_TEST_LOCK_DIR moves it only for a
  // binary run from its own build tree (the tests): an installed build always uses /run/robstrided.
  static std::string default_directory();

  // Takes the lock or says who holds it and what to do.
  static Result<BusLock, std::string> acquire(std::string_view interface, std::string_view program,
                                              const std::string& directory = default_directory());

  // Who holds `interface` now, if anyone.
  static std::optional<LockOwner> owner(std::string_view interface, const std::string& directory = default_directory());

  BusLock(BusLock&& other) noexcept;
  BusLock& operator=(BusLock&& other) noexcept;
  BusLock(const BusLock&) = delete;
  BusLock& operator=(const BusLock&) = delete;
  ~BusLock();

  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  BusLock(int fd, std::string path) noexcept : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

}  // namespace robstride::can
