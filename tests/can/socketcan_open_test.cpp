// SPDX-License-Identifier: Apache-2.0
// Opening a SocketCAN interface fails with an actionable message on any
// machine: with no CAN in the kernel, or with CAN but no such interface.
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <cerrno>

#include "robstride/can/socketcan_port.hpp"

using namespace robstride::can;

namespace {

bool kernel_has_can() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd >= 0) {
    close(fd);
    return true;
  }
  return errno != EAFNOSUPPORT && errno != EPROTONOSUPPORT;
}

}  // namespace

TEST_CASE("opening an interface that cannot be opened says why") {
  const auto result = SocketCanPort::open("robstride-no-such-can9", {});
  REQUIRE_FALSE(result.ok());
  if (kernel_has_can()) {
    CHECK(result.error().kind == OpenErrorKind::no_such_interface);
    CHECK_THAT(result.error().message, Catch::Contains("'robstride-no-such-can9' does not exist") &&
                                           Catch::Contains("CAN interfaces on this machine"));
  } else {
    CHECK(result.error().kind == OpenErrorKind::no_can_support);
    CHECK_THAT(result.error().message, Catch::Contains("this kernel has no CAN support"));
  }
}
