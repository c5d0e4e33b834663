// SPDX-License-Identifier: Apache-2.0
#include "bus_check_command.hpp"

#include <fmt/format.h>

#include <ostream>

#include "robstride/can/bus_lock.hpp"
#include "robstride/can/interfaces.hpp"
#include "robstride/can/socketcan_port.hpp"

namespace robstridectl {

int run_bus_check(const std::vector<std::string>& interfaces, std::ostream& out, std::ostream& err) {
  int failures = 0;
  for (const std::string& name : interfaces) {
    if (const auto owner = robstride::can::BusLock::owner(name)) {
      out << fmt::format("{}: owned by {} (PID {}); not opened\n", name, owner->program, owner->pid);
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
