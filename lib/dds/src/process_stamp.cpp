// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/process_stamp.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace robstride::dds {

namespace {

std::optional<std::string> first_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) {
    return std::nullopt;
  }
  return line;
}

// Field 22 of a stat line; the command name (field 2) may hold spaces and parentheses, so
// counting starts after its last ')'.
std::optional<std::uint64_t> start_ticks_in(const std::string& stat) {
  const std::size_t name_end = stat.rfind(')');
  if (name_end == std::string::npos) {
    return std::nullopt;
  }
  std::istringstream fields(stat.substr(name_end + 1));
  std::string field;
  for (int index = 3; index <= 22; ++index) {
    if (!(fields >> field)) {
      return std::nullopt;
    }
  }
  std::uint64_t ticks = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), ticks);
  if (error != std::errc{} || end != field.data() + field.size()) {
    return std::nullopt;
  }
  return ticks;
}

std::string process_dir(long pid, const std::filesystem::path& proc) { return (proc / std::to_string(pid)).string(); }

}  // namespace

ProcessStamp ProcessStamp::of_self(const std::filesystem::path& proc) {
  ProcessStamp stamp;
  const std::filesystem::path self = std::filesystem::read_symlink(proc / "self");
  stamp.pid = std::stol(self.filename().string());
  const auto ticks = start_ticks_of(stamp.pid, proc);
  const auto boot = first_line(proc / "sys/kernel/random/boot_id");
  std::error_code error;
  const std::filesystem::path ns = std::filesystem::read_symlink(proc / "self/ns/pid", error);
  if (!ticks || !boot || error) {
    throw std::runtime_error(
        fmt::format("cannot read this process's start time, boot id or pid namespace from {}", proc.string()));
  }
  stamp.start_ticks = *ticks;
  stamp.boot_id = *boot;
  stamp.pid_namespace = ns.string();
  return stamp;
}

std::optional<std::uint64_t> start_ticks_of(long pid, const std::filesystem::path& proc) {
  const auto stat = first_line(std::filesystem::path(process_dir(pid, proc)) / "stat");
  return stat ? start_ticks_in(*stat) : std::nullopt;
}

std::optional<std::string> claim_problem(const ProcessStamp& claimed, const ProcessStamp& here,
                                         const std::filesystem::path& proc) {
  if (!claimed.same_host_as(here)) {
    return std::nullopt;
  }
  const auto ticks = start_ticks_of(claimed.pid, proc);
  if (!ticks) {
    return fmt::format("pid {} is not running on this host", claimed.pid);
  }
  const auto name = first_line(std::filesystem::path(process_dir(claimed.pid, proc)) / "comm");
  if (name != "robstrided") {
    return fmt::format("pid {} on this host is {}, not robstrided", claimed.pid, name ? "'" + *name + "'" : "unknown");
  }
  if (*ticks != claimed.start_ticks) {
    return fmt::format(
        "pid {} on this host is a robstrided that started at tick {}, not at tick {} as announced (a restarted "
        "daemon's old announcement, or a copy)",
        claimed.pid, *ticks, claimed.start_ticks);
  }
  return std::nullopt;
}

}  // namespace robstride::dds
