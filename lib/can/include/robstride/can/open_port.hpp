// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/can/socketcan_port.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::can {

struct PortOptions {
  std::vector<CanFilter> filters;      // empty: every frame
  std::uint32_t bitrate = 1000000;     // SocketCAN: only for the "bring it up" hint
  std::uint32_t serial_baud = 921600;  // serial:PATH: the adapter's tty speed
};

// The bus behind `interface`: "serial:PATH" is RobStride's USB-CAN adapter (SerialPort), anything
// else a SocketCAN interface (SocketCanPort). Errors say what failed and what to do.
Result<std::unique_ptr<Port>, OpenError> open_port(std::string_view interface, const PortOptions& options);

}  // namespace robstride::can
