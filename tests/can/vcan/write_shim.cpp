// SPDX-License-Identifier: Apache-2.0
#include "write_shim.hpp"

#include <sys/socket.h>
#include <sys/types.h>

#include <cerrno>

extern "C" ssize_t __real_write(int fd, const void* buffer, size_t count);  // NOLINT(bugprone-reserved-identifier)

namespace write_shim {
std::atomic<int> failures_left{0};
std::atomic<int> failure_errno{ENOBUFS};
}  // namespace write_shim

namespace {
bool is_can_socket(int fd) {
  int domain = 0;
  socklen_t length = sizeof(domain);
  return getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &domain, &length) == 0 && domain == AF_CAN;
}
}  // namespace

// Linked with -Wl,--wrap=write into this test binary only: lets a test make
// the kernel's transmit path report a full queue, which vcan never does (it
// transmits synchronously, and the VM's kernel has no qdisc that holds frames).
extern "C" ssize_t __wrap_write(int fd, const void* buffer, size_t count) {  // NOLINT(bugprone-reserved-identifier)
  if (write_shim::failures_left.load() > 0 && is_can_socket(fd)) {
    write_shim::failures_left.fetch_sub(1);
    errno = write_shim::failure_errno.load();
    return -1;
  }
  return __real_write(fd, buffer, count);
}
