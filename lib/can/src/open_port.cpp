// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/open_port.hpp"

#include "robstride/can/interfaces.hpp"
#include "robstride/can/serial_port.hpp"

namespace robstride::can {

Result<std::unique_ptr<Port>, OpenError> open_port(std::string_view interface, const PortOptions& options) {
  if (const auto path = serial_path(interface)) {
    SerialOptions serial;
    serial.baud = options.serial_baud;
    serial.filters = options.filters;
    auto port = SerialPort::open(*path, serial);
    if (!port.ok()) {
      return port.error();
    }
    return std::unique_ptr<Port>(std::move(port).value());
  }
  SocketCanOptions socketcan;
  socketcan.filters = options.filters;
  socketcan.bitrate = options.bitrate;
  auto port = SocketCanPort::open(interface, socketcan);
  if (!port.ok()) {
    return port.error();
  }
  return std::unique_ptr<Port>(std::move(port).value());
}

}  // namespace robstride::can
