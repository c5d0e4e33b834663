#include "robstride/can/interfaces.hpp"

#include <algorithm>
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

}  // namespace robstride::can
