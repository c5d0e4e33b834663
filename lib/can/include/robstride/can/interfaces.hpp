// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robstride::can {

// Names of the CAN network interfaces this machine has (can0, vcan0, slcan0…),
// read from /sys/class/net; sorted.
std::vector<std::string> list_can_interfaces();

// "vcan0, can1", or "none" when there is none.
std::string describe_can_interfaces();

// True for virtual CAN interfaces, which take no bitrate.
bool is_virtual_can(std::string_view name);

// Why `name` cannot be a Linux network interface name (1..15 characters, not "." or "..", no '/',
// ':' or white space); nothing when it can. It names lock files and sockets, so nothing else may pass.
std::optional<std::string> interface_name_problem(std::string_view name);

// "serial:PATH" names RobStride's USB-CAN adapter on the tty PATH (SerialPort); the path, or nothing
// for a SocketCAN interface name.
std::optional<std::string_view> serial_path(std::string_view interface) noexcept;

// Why `interface` (a SocketCAN name, or serial: and an absolute tty path) cannot name a bus;
// nothing when it can.
std::optional<std::string> bus_interface_problem(std::string_view interface);

// The name a bus's lock goes by: a SocketCAN interface's own, or "serial-" and the tty's name after
// symlinks (serial-ttyUSB0), so two paths to one adapter (/dev/serial/by-id/…) share one lock.
std::string bus_lock_key(std::string_view interface);

}  // namespace robstride::can
