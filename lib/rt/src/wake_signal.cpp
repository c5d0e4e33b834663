// SPDX-License-Identifier: Apache-2.0
#include "robstride/rt/wake_signal.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <system_error>

namespace robstride::rt {

WakeSignal::WakeSignal() : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) {
    throw std::runtime_error("eventfd for a bus thread's wake-up failed: " + std::system_category().message(errno));
  }
}

WakeSignal::~WakeSignal() { ::close(fd_); }

void WakeSignal::raise() const noexcept {
  static_cast<void>(eventfd_write(fd_, 1));  // only fails when the counter is full: raised anyway
}

void WakeSignal::lower() const noexcept {
  eventfd_t count = 0;
  static_cast<void>(eventfd_read(fd_, &count));  // EAGAIN: it was not raised
}

}  // namespace robstride::rt
