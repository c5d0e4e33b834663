// SPDX-License-Identifier: Apache-2.0
// Runs the SocketCAN tests when vcan0 exists; otherwise exits 77, which ctest
// reports as skipped. With ROBSTRIDE_REQUIRE_CAN=1 (CI inside the vcan VM) a
// missing vcan0 is a failure instead.
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "catch_run.hpp"

namespace {

const char* missing_can_reason() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return "this kernel has no CAN support (socket(PF_CAN) failed)";
  }
  close(fd);
  if (if_nametoindex("vcan0") == 0) {
    return "there is no vcan0 interface (sudo modprobe vcan && sudo ip link add vcan0 type vcan && "
           "sudo ip link set vcan0 up)";
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (const char* reason = missing_can_reason()) {
    const char* required = std::getenv("ROBSTRIDE_REQUIRE_CAN");  // NOLINT(concurrency-mt-unsafe)
    if (required != nullptr && std::strcmp(required, "1") == 0) {
      std::cerr << "FAILED: SocketCAN tests required but " << reason << '\n';
      return 1;
    }
    std::cout << "SKIPPED: SocketCAN tests need vcan0: " << reason
              << ". They run for real in CI inside ../shared/vcan-vm.\n";
    return 77;
  }
  return run_catch_session(argc, argv);
}
