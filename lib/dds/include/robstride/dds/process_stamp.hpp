// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace robstride::dds {

// A process as Linux tells it: enough for a client on the same host (same boot, same pid
// namespace) to check that a pid still is the process that announced itself, and not a
// restarted, exited or reused one, or a copy of its announcement.
struct ProcessStamp {
  long pid = 0;
  std::uint64_t start_ticks = 0;  // /proc/PID/stat field 22: clock ticks after boot
  std::string boot_id;            // /proc/sys/kernel/random/boot_id
  std::string pid_namespace;      // the link /proc/self/ns/pid, "pid:[4026531836]"

  // This process's; throws std::runtime_error when /proc cannot tell.
  static ProcessStamp of_self(const std::filesystem::path& proc = "/proc");
  [[nodiscard]] bool same_host_as(const ProcessStamp& other) const noexcept {
    return boot_id == other.boot_id && pid_namespace == other.pid_namespace;
  }
};

// PID's start time from PROC/PID/stat, or nothing when no such process is running.
std::optional<std::uint64_t> start_ticks_of(long pid, const std::filesystem::path& proc = "/proc");

// Why `claimed` cannot be this host's robstrided now (it exited; its pid is another program's;
// it started at another time), or nothing when it can be, or when it cannot be checked from
// `here` (another host or pid namespace).
std::optional<std::string> claim_problem(const ProcessStamp& claimed, const ProcessStamp& here,
                                         const std::filesystem::path& proc = "/proc");

}  // namespace robstride::dds
