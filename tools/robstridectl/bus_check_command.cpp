// SPDX-License-Identifier: Apache-2.0
#include "bus_check_command.hpp"

#include <fmt/format.h>

#include <poll.h>

#include <array>
#include <chrono>
#include <ostream>

#include "robstride/can/bus_lock.hpp"
#include "robstride/can/interfaces.hpp"
#include "robstride/can/serial_port.hpp"
#include "robstride/can/socketcan_port.hpp"

namespace robstridectl {

namespace {

// A serial adapter opens at its baud; then 0.5 s of listening says whether what arrives is AT frames
// (motors answer only when asked, so silence is normal) or bytes at another baud.
bool check_serial(const std::string& name, std::ostream& out, std::ostream& err) {
  const auto path = robstride::can::serial_path(name);
  auto port = robstride::can::SerialPort::open(*path, {});
  if (!port.ok()) {
    err << "robstridectl bus-check: " << port.error().message << '\n';
    return false;
  }
  std::array<robstride::can::ReceivedFrame, 32> frames{};
  std::size_t received = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < until) {
    pollfd p{port.value()->wait_fd(), POLLIN, 0};
    ::poll(&p, 1, 50);
    received += port.value()->receive(frames);
  }
  const std::uint64_t skipped = port.value()->skipped_bytes();
  if (received == 0 && skipped > 0) {
    err << fmt::format(
        "robstridectl bus-check: {}: {} bytes in 0.5 s and no AT frame among them: the adapter runs at another "
        "baud, or this tty is not RobStride's USB-CAN adapter (it runs at 921600)\n",
        name, skipped);
    return false;
  }
  out << fmt::format("{}: ok, opened at 921600 baud; {} frame(s) in 0.5 s{}\n", name, received,
                     received == 0 ? " (motors answer only when asked: robstridectl --direct " + name + " scan)" : "");
  return true;
}

}  // namespace

int run_bus_check(const std::vector<std::string>& interfaces, std::ostream& out, std::ostream& err) {
  int failures = 0;
  for (const std::string& name : interfaces) {
    if (const auto owner = robstride::can::BusLock::owner(name)) {
      out << fmt::format("{}: owned by {} (PID {}); not opened\n", name, owner->program, owner->pid);
      continue;
    }
    if (const auto problem = robstride::can::bus_interface_problem(name)) {
      err << "robstridectl bus-check: " << *problem << '\n';
      ++failures;
      continue;
    }
    if (robstride::can::serial_path(name)) {
      failures += check_serial(name, out, err) ? 0 : 1;
      continue;
    }
    const auto port = robstride::can::SocketCanPort::open(name, {});
    if (!port.ok()) {
      err << "robstridectl bus-check: " << port.error().message << '\n';
      ++failures;
      continue;
    }
    out << fmt::format("{}: ok, {}\n", name, robstride::can::bus_state_name(port.value()->state()));
  }
  if (interfaces.empty()) {
    out << "CAN interfaces on this machine: " << robstride::can::describe_can_interfaces() << '\n';
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace robstridectl
