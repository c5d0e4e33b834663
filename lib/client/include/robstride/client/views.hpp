// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/core/motor_event.hpp"
#include "robstride/core/setpoint.hpp"

namespace robstride::client {

// One motor in one of the daemon's state samples. A mode or lifecycle this client does not know
// (a newer daemon) is empty and named "?".
struct MotorView {
  std::string bus;
  std::string name;
  int id = 0;
  std::optional<core::ControlMode> mode;
  std::optional<core::Lifecycle> lifecycle;
  int run_mode = -1;  // the motor's run_mode register as last read; -1 before it was
  bool configured = false;
  unsigned fault_bits = 0;
  std::uint32_t fault_word = 0;
  std::uint32_t warning_word = 0;
  double position = 0, velocity = 0, torque = 0, temperature = 0;
  std::int64_t feedback_age_ns = -1;  // -1: never heard
  std::uint64_t applied_sequence = 0;
  std::string model;  // rs-00 …
  std::uint64_t clamped_setpoints = 0;
  // When the daemon next sends this motor a command (CLOCK_MONOTONIC, so only on the daemon's
  // host): a client may time its setpoints to arrive just before it.
  std::int64_t next_slot_ns = 0;
  // What the newest command frame the daemon sent this motor asked for, after its limits; nothing
  // where it asked for nothing (a stopped motor: all three).
  std::optional<double> sent_position, sent_velocity, sent_current;
};

struct BusView {
  std::string bus;
  std::uint64_t sequence = 0;
  std::int64_t wall_ns = 0;
  std::vector<MotorView> motors;
};

struct DiagnosticsView {
  std::string bus, interface, bus_state;
  double bus_load = 0;
  std::int64_t error_p99_ns = 0, error_max_ns = 0;
  std::uint64_t overruns = 0, error_frames = 0, frames_dropped = 0, send_failed = 0;
};

struct EventView {
  std::string bus, motor, kind, message;
  std::int64_t wall_ns = 0;
};

std::string_view mode_name(std::optional<core::ControlMode> mode) noexcept;
std::string_view lifecycle_name(std::optional<core::Lifecycle> lifecycle) noexcept;
// BUS:ID, the name every tool accepts beside the configured one.
std::string where(const MotorView& motor);

// How old a sample stamped `wall_ns` (the daemon's wall clock) is now, by this host's wall clock.
std::int64_t sample_age_ns(std::int64_t wall_ns);
// Older than these, a sample is shown as stale: the daemon publishes state at its motors' rate and
// diagnostics every second (by default), so it is stopped, hung or starved.
inline constexpr std::int64_t kStaleStateNs = 1'000'000'000;
inline constexpr std::int64_t kStaleDiagnosticsNs = 3'000'000'000;

}  // namespace robstride::client
