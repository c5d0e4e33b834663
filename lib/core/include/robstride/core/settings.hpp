// SPDX-License-Identifier: Apache-2.0
// What each bus and motor runs with: the daemon's configuration as the core sees it, already
// checked (lib/config reads the YAML into these; the core knows no file format).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "robstride/core/limits.hpp"
#include "robstride/core/named.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::core {

// Motors one daemon serves: each fits one sample of the parameters topic
// (idl: sequence<MotorParameters_, 128>); a bus serves kMaxMotorsPerBus.
inline constexpr std::size_t kMaxMotors = 128;

// What a motor does when its command watchdog fires.
enum class TimeoutAction : std::uint8_t {
  damp,     // MIT with kp = 0 and damp_kd: the joint can be moved by hand, slowly
  hold,     // hold the position measured when the watchdog fired
  disable,  // stop (type 4): the motor goes limp
};

// What a motor does when its measured position leaves the position limits by more than the margin.
enum class PositionLimitAction : std::uint8_t {
  hold,     // hold the nearest limit (MIT with the hold gains; CSP at the limit; velocity and current at 0)
  damp,     // MIT damp; in CSP, velocity and current mode the same as hold
  disable,  // stop (type 4): the joint coasts on; only with a brake or enough friction (docs/safety.md)
};

// The MIT gains of every hold the daemon commands by itself: after a timeout, past a position limit, a
// client's hold setpoint. Never a client's last gains (they may be kp 0).
struct HoldGains {
  float kp = 0;
  float kd = 0;
};

// A model's default hold gains: stiff enough to hold an unloaded joint, soft enough not to jump.
HoldGains default_hold_gains(const protocol::Ranges& ranges) noexcept;

// What sends a motor's frames.
enum class Trigger : std::uint8_t {
  clock,     // its slot, at rate_hz
  setpoint,  // a fresh setpoint at once (at most rate_hz); the clock polls at min_rate_hz meanwhile
};

struct MotorSettings {
  std::string name;
  std::uint8_t id = 0;
  protocol::ModelSpec spec;
  // private_can or mit; the daemon speaks private messages and bridges them for mit (mit_bridge.hpp).
  protocol::Protocol protocol = protocol::Protocol::private_can;
  double rate_hz = 100;  // with trigger setpoint: the most frames a second
  Trigger trigger = Trigger::clock;
  double min_rate_hz = 0;               // trigger setpoint: the clock's poll rate; 0 for clock (rate_hz)
  ControlMode mode = ControlMode::mit;  // the mode at start
  MotorLimits limits;
  int command_timeout_ms = 100;
  TimeoutAction on_timeout = TimeoutAction::damp;
  bool latch_timeout = false;  // after a timeout, wait for an explicit clear, not just a new setpoint
  float damp_kd = 1.0F;
  int motor_can_timeout_ms = 200;  // written to canTimeout (0x7028); 0 turns the motor's watchdog off
  std::vector<std::pair<std::string, double>> params;  // applied and verified at start
  bool enable_on_start = false;
  PositionLimitAction on_position_limit = PositionLimitAction::hold;
  float position_limit_margin = 0.1F;  // rad past a limit before on_position_limit acts
  // rad inside a limit from which no frame may push outward (MIT torque and velocity, spd_ref, iq_ref)
  float position_limit_approach = 0.1F;
  HoldGains hold;
  int store_min_interval_ms = 1000;  // flash-wear guard: at most one store per interval
  int stores_per_hour = 60;          // … and this many an hour
};

struct BusSettings {
  std::string name;
  std::string interface;  // "sim" or a SocketCAN interface
  std::uint32_t bitrate = 1'000'000;
  std::uint32_t serial_baud = 921'600;  // interface serial:PATH: the USB-CAN adapter's tty speed
  std::uint8_t host_id = 0xFD;
  double max_load = 0.8;
  SchedulePlan schedule = SchedulePlan::spread;
  // Where in its slot spacing this bus's slots fall, 0 to 1, on a grid every bus shares: buses
  // whose threads share the host's cores, staggered (stagger_buses), do not all wake at once.
  double phase = 0;
  std::vector<MotorSettings> motors;
};

// Gives bus i of n the phase i / n.
void stagger_buses(std::span<BusSettings> buses) noexcept;

struct RealtimeSettings {
  int priority = 0;  // SCHED_FIFO 1..99 for bus threads; 0 leaves them SCHED_OTHER
  std::vector<int> cpus;
  bool lock_memory = false;  // mlockall
};

inline constexpr std::array<Named<TimeoutAction>, 3> kTimeoutActions{{
    {TimeoutAction::damp, "damp"},
    {TimeoutAction::hold, "hold"},
    {TimeoutAction::disable, "disable"},
}};
inline constexpr std::array<Named<PositionLimitAction>, 3> kPositionLimitActions{{
    {PositionLimitAction::hold, "hold"},
    {PositionLimitAction::damp, "damp"},
    {PositionLimitAction::disable, "disable"},
}};
inline constexpr std::array<Named<Trigger>, 2> kTriggers{{
    {Trigger::clock, "clock"},
    {Trigger::setpoint, "setpoint"},
}};

constexpr std::string_view timeout_action_name(TimeoutAction action) noexcept {
  return name_in(kTimeoutActions, action);
}
constexpr std::optional<TimeoutAction> timeout_action_named(std::string_view name) noexcept {
  return value_in(kTimeoutActions, name);
}
constexpr std::string_view position_limit_action_name(PositionLimitAction action) noexcept {
  return name_in(kPositionLimitActions, action);
}
constexpr std::optional<PositionLimitAction> position_limit_action_named(std::string_view name) noexcept {
  return value_in(kPositionLimitActions, name);
}
constexpr std::string_view trigger_name(Trigger trigger) noexcept { return name_in(kTriggers, trigger); }
constexpr std::optional<Trigger> trigger_named(std::string_view name) noexcept { return value_in(kTriggers, name); }
// The rate a motor's clock polls at: rate_hz, or min_rate_hz with trigger setpoint.
double clock_rate_hz(const MotorSettings& motor) noexcept;

}  // namespace robstride::core
