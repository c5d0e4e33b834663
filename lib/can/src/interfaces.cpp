// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/interfaces.hpp"

#include <fmt/format.h>
#include <net/if.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

namespace robstride::can {

namespace {
// ARPHRD_CAN from linux/if_arp.h, as /sys/class/net/*/type prints it.
constexpr int kArphrdCan = 280;
}  // namespace

std::vector<std::string> list_can_interfaces() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/sys/class/net", ec)) {
    std::ifstream type_file(entry.path() / "type");
    int type = 0;
    if (type_file >> type && type == kArphrdCan) {
      names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string describe_can_interfaces() {
  const auto names = list_can_interfaces();
  if (names.empty()) {
    return "none";
  }
  std::string out;
  for (const auto& name : names) {
    out += (out.empty() ? "" : ", ") + name;
  }
  return out;
}

bool is_virtual_can(std::string_view name) { return name.starts_with("vcan") || name.starts_with("vxcan"); }

std::optional<std::string> interface_name_problem(std::string_view name) {
  if (name.empty() || name.size() >= IFNAMSIZ) {
    return fmt::format("'{}' is not a network interface name: it must have 1 to {} characters", name, IFNAMSIZ - 1);
  }
  if (name == "." || name == "..") {
    return fmt::format("'{}' is not a network interface name", name);
  }
  const auto bad = std::find_if(name.begin(), name.end(), [](char c) {
    return c == '/' || c == ':' || std::isspace(static_cast<unsigned char>(c)) != 0 ||
           std::iscntrl(static_cast<unsigned char>(c)) != 0;
  });
  if (bad != name.end()) {
    return fmt::format(
        "'{}' is not a network interface name: '/', ':', white space and control characters are not "
        "allowed (e.g. can0, vcan0)",
        name);
  }
  return std::nullopt;
}

std::optional<std::string_view> serial_path(std::string_view interface) noexcept {
  constexpr std::string_view kPrefix = "serial:";
  if (!interface.starts_with(kPrefix)) {
    return std::nullopt;
  }
  return interface.substr(kPrefix.size());
}

std::optional<std::string> bus_interface_problem(std::string_view interface) {
  const auto path = serial_path(interface);
  if (!path) {
    return interface_name_problem(interface);
  }
  constexpr std::size_t kMaxPath = 200;
  const bool plain = std::none_of(path->begin(), path->end(), [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0 || std::iscntrl(static_cast<unsigned char>(c)) != 0;
  });
  if (!path->starts_with('/') || path->size() > kMaxPath || !plain || path->find("/../") != std::string_view::npos) {
    return fmt::format(
        "'{}' is not a serial adapter: after 'serial:' give the tty's absolute path, without white space or '..' "
        "(serial:/dev/ttyUSB0, or serial:/dev/serial/by-id/… to survive replugging into another port)",
        interface);
  }
  return std::nullopt;
}

std::string bus_lock_key(std::string_view interface) {
  const auto path = serial_path(interface);
  if (!path) {
    return std::string(interface);
  }
  std::error_code ignored;
  const std::filesystem::path real = std::filesystem::weakly_canonical(std::string(*path), ignored);
  std::string key = "serial-" + (real.empty() ? std::filesystem::path(std::string(*path)) : real).filename().string();
  std::replace_if(
      key.begin(), key.end(), [](char c) { return c == ':' || std::isspace(static_cast<unsigned char>(c)) != 0; }, '-');
  return key.size() < IFNAMSIZ ? key : key.substr(0, IFNAMSIZ - 1);
}

}  // namespace robstride::can
