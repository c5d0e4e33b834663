// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

// The firmware's numbers, in one place: parameter indices, run modes and the
// canTimeout tick. Everything that talks to a motor (daemon, robstridectl,
// simulator) takes them from here.
namespace robstride::protocol {

// Indices of the 0x70xx "protocol" parameter table (manual §4.1.13).
namespace param_index {
inline constexpr std::uint16_t run_mode = 0x7005;
inline constexpr std::uint16_t iq_ref = 0x7006;
inline constexpr std::uint16_t spd_ref = 0x700A;
inline constexpr std::uint16_t limit_torque = 0x700B;
inline constexpr std::uint16_t cur_kp = 0x7010;
inline constexpr std::uint16_t cur_ki = 0x7011;
inline constexpr std::uint16_t cur_filt_gain = 0x7014;
inline constexpr std::uint16_t loc_ref = 0x7016;
inline constexpr std::uint16_t limit_spd = 0x7017;
inline constexpr std::uint16_t limit_cur = 0x7018;
inline constexpr std::uint16_t mech_pos = 0x7019;
inline constexpr std::uint16_t iqf = 0x701A;
inline constexpr std::uint16_t mech_vel = 0x701B;
inline constexpr std::uint16_t vbus = 0x701C;
inline constexpr std::uint16_t rotation = 0x701D;
inline constexpr std::uint16_t loc_kp = 0x701E;
inline constexpr std::uint16_t spd_kp = 0x701F;
inline constexpr std::uint16_t spd_ki = 0x7020;
inline constexpr std::uint16_t spd_filt_gain = 0x7021;
inline constexpr std::uint16_t acc_rad = 0x7022;
inline constexpr std::uint16_t vel_max = 0x7024;
inline constexpr std::uint16_t acc_set = 0x7025;
inline constexpr std::uint16_t epscan_time = 0x7026;
inline constexpr std::uint16_t can_timeout = 0x7028;
inline constexpr std::uint16_t zero_sta = 0x7029;
inline constexpr std::uint16_t damper = 0x702A;
inline constexpr std::uint16_t add_offset = 0x702B;
inline constexpr std::uint16_t alveolous_open = 0x702C;
inline constexpr std::uint16_t iq_test = 0x702D;
inline constexpr std::uint16_t dcc_set = 0x702E;
}  // namespace param_index

// run_mode (0x7005) values.
namespace run_mode {
inline constexpr std::int32_t operation_control = 0;  // type-1 MIT frames
inline constexpr std::int32_t profile_position = 1;   // PP: loc_ref with vel_max / acc_set
inline constexpr std::int32_t velocity = 2;
inline constexpr std::int32_t current = 3;
inline constexpr std::int32_t csp = 5;
inline constexpr std::int32_t unknown = -1;  // not a firmware value: not read yet
}  // namespace run_mode

// canTimeout (0x7028) counts in 1/20000 s; 0 turns the motor's watchdog off.
inline constexpr std::uint32_t kCanTimeoutTicksPerSecond = 20'000;
inline constexpr std::int64_t kCanTimeoutTickNs = 1'000'000'000 / kCanTimeoutTicksPerSecond;

constexpr double can_timeout_ticks(int milliseconds) noexcept {
  return static_cast<double>(milliseconds) * (kCanTimeoutTicksPerSecond / 1000.0);
}

}  // namespace robstride::protocol
