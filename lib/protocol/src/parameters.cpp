// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <limits>

namespace robstride::protocol {

namespace {

constexpr std::array<double, 5> kRunModes{0, 1, 2, 3, 5};
constexpr std::array<double, 2> kSwitch{0, 1};

constexpr ParamInfo entry(ParamClass param_class, std::uint16_t index, std::string_view name, ParamType type,
                          ParamAccess access, std::string_view unit, RangeRule range, std::string_view default_text,
                          std::string_view description, double fixed_min = 0, double fixed_max = 0,
                          std::span<const double> allowed = {}, bool cybergear_only = false) {
  return ParamInfo{index,     name,    type,         access,      unit,           range,      fixed_min,
                   fixed_max, allowed, default_text, description, cybergear_only, param_class};
}

constexpr auto OWNED = ParamClass::daemon_owned;
constexpr auto LIMIT = ParamClass::limit;
constexpr auto ZERO = ParamClass::zero_frame;
constexpr auto MEASURED = ParamClass::measured;
constexpr auto TUNING = ParamClass::tuning;

constexpr auto RW = ParamAccess::read_write;
constexpr auto RO = ParamAccess::read_only;

// Defaults are the RS00 manual's unless noted; ranges that depend on the model
// are expressed as a RangeRule and resolved against the motor's ModelSpec.
constexpr std::array kTable{
    entry(OWNED, 0x7005, "run_mode", ParamType::u8, RW, "enum", RangeRule::none, "0",
          "control mode: 0 operation control (MIT), 1 position PP (profile), 2 velocity, 3 current, 5 position CSP", 0,
          0, kRunModes),
    entry(OWNED, 0x7006, "iq_ref", ParamType::f32, RW, "A", RangeRule::current_signed, "0",
          "current-mode Iq command (run_mode 3)"),
    entry(OWNED, 0x700A, "spd_ref", ParamType::f32, RW, "rad/s", RangeRule::velocity_signed, "0",
          "velocity-mode speed command (run_mode 2)"),
    entry(LIMIT, 0x700B, "limit_torque", ParamType::f32, RW, "N·m", RangeRule::torque_limit, "T_max", "torque limit"),
    entry(TUNING, 0x7010, "cur_kp", ParamType::f32, RW, "", RangeRule::non_negative, "0.17 (RS04 0.05)",
          "current-loop Kp"),
    entry(TUNING, 0x7011, "cur_ki", ParamType::f32, RW, "", RangeRule::non_negative, "0.012 (RS04 0.05)",
          "current-loop Ki"),
    entry(TUNING, 0x7014, "cur_filt_gain", ParamType::f32, RW, "", RangeRule::fixed, "0.1", "current filter gain", 0.0,
          1.0),
    entry(OWNED, 0x7016, "loc_ref", ParamType::f32, RW, "rad", RangeRule::none, "0",
          "position command for PP (run_mode 1) and CSP (run_mode 5)"),
    entry(LIMIT, 0x7017, "limit_spd", ParamType::f32, RW, "rad/s", RangeRule::velocity_limit, "",
          "CSP speed limit (no effect in PP mode, which uses vel_max)"),
    entry(LIMIT, 0x7018, "limit_cur", ParamType::f32, RW, "A", RangeRule::current_limit, "",
          "current limit in velocity and position modes"),
    entry(MEASURED, 0x7019, "mechPos", ParamType::f32, RO, "rad", RangeRule::none, "",
          "load-side multi-turn mechanical angle"),
    entry(MEASURED, 0x701A, "iqf", ParamType::f32, RO, "A", RangeRule::none, "",
          "filtered Iq (reads 0 with torque off)"),
    entry(MEASURED, 0x701B, "mechVel", ParamType::f32, RO, "rad/s", RangeRule::none, "", "load-side speed"),
    entry(MEASURED, 0x701C, "VBUS", ParamType::f32, RO, "V", RangeRule::none, "", "bus voltage"),
    entry(MEASURED, 0x701D, "rotation", ParamType::i16, RO, "turns", RangeRule::none, "", "turn count (CyberGear only)",
          0, 0, {}, true),
    entry(TUNING, 0x701E, "loc_kp", ParamType::f32, RW, "", RangeRule::non_negative,
          "40 (RS03 60, RS04 80, CyberGear 30)", "position-loop Kp"),
    entry(TUNING, 0x701F, "spd_kp", ParamType::f32, RW, "", RangeRule::non_negative, "6 (CyberGear 1)",
          "speed-loop Kp"),
    entry(TUNING, 0x7020, "spd_ki", ParamType::f32, RW, "", RangeRule::non_negative, "0.02 (CyberGear 0.002)",
          "speed-loop Ki"),
    entry(TUNING, 0x7021, "spd_filt_gain", ParamType::f32, RW, "", RangeRule::fixed, "0.1", "speed filter gain", 0.0,
          1.0),
    entry(TUNING, 0x7022, "acc_rad", ParamType::f32, RW, "rad/s²", RangeRule::non_negative, "20",
          "velocity-mode acceleration"),
    entry(LIMIT, 0x7024, "vel_max", ParamType::f32, RW, "rad/s", RangeRule::velocity_limit, "10",
          "PP profile speed (writing 0 stops a PP move along its profile)"),
    entry(TUNING, 0x7025, "acc_set", ParamType::f32, RW, "rad/s²", RangeRule::non_negative, "10",
          "PP profile acceleration"),
    entry(TUNING, 0x7026, "EPScan_time", ParamType::u16, RW, "step", RangeRule::fixed, "1",
          "active-report period: 1 = 10 ms, each +1 adds 5 ms", 1.0, 65535.0),
    entry(OWNED, 0x7028, "canTimeout", ParamType::u32, RW, "1/20000 s", RangeRule::none, "0",
          "CAN watchdog: 20000 = 1 s, 0 = off; on silence the motor drops to reset mode"),
    entry(ZERO, 0x7029, "zero_sta", ParamType::u8, RW, "enum", RangeRule::none, "0",
          "power-up angle window: 0 = 0..2π, 1 = -π..π (save with type 22)", 0, 0, kSwitch),
    entry(TUNING, 0x702A, "damper", ParamType::u8, RW, "switch", RangeRule::none, "0",
          "1 disables the un-powered back-drive damping protection", 0, 0, kSwitch),
    entry(ZERO, 0x702B, "add_offset", ParamType::f32, RW, "rad", RangeRule::none, "0",
          "constant shift of the zero position"),
    entry(TUNING, 0x702C, "alveolous_open", ParamType::u8, RW, "switch", RangeRule::none, "0",
          "cogging compensation (operation-control mode, after cogging calibration)", 0, 0, kSwitch),
    entry(TUNING, 0x702D, "iq_test", ParamType::u8, RW, "switch", RangeRule::none, "0",
          "longer, more accurate initialisation calibration at boot", 0, 0, kSwitch),
    entry(TUNING, 0x702E, "dcc_set", ParamType::f32, RW, "rad/s²", RangeRule::non_negative, "10",
          "PP deceleration (used when the firmware separates it from acc_set)"),
};

struct NameAlias {
  std::string_view alias;
  std::uint16_t index;
};

// Spellings printed by MotorBridge's docs and other drivers.
constexpr std::array<NameAlias, 2> kNameAliases{{
    {"cur_filter_gain", 0x7014},
    {"spd_filter_gain", 0x7021},
}};

bool equal_ignoring_case(std::string_view a, std::string_view b) noexcept {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

template <typename T>
Result<ParamBytes, ParamValueError> pack_integer(double value) noexcept {
  if (value != std::floor(value)) {
    return ParamValueError::not_integer;
  }
  if (value < static_cast<double>(std::numeric_limits<T>::min()) ||
      value > static_cast<double>(std::numeric_limits<T>::max())) {
    return ParamValueError::out_of_type;
  }
  const auto bits = static_cast<std::uint32_t>(static_cast<std::make_unsigned_t<T>>(static_cast<T>(value)));
  return ParamBytes{static_cast<std::uint8_t>(bits), static_cast<std::uint8_t>(bits >> 8),
                    static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 24)};
}

std::uint32_t little_endian_u32(const ParamBytes& b) noexcept {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

}  // namespace

std::span<const ParamInfo> parameter_table() noexcept { return kTable; }

const ParamInfo* find_parameter(std::uint16_t index) noexcept {
  const auto* found =
      std::find_if(kTable.begin(), kTable.end(), [index](const ParamInfo& p) { return p.index == index; });
  return found == kTable.end() ? nullptr : &*found;
}

const ParamInfo* find_parameter(std::string_view name) noexcept {
  for (const ParamInfo& p : kTable) {
    if (equal_ignoring_case(p.name, name)) {
      return &p;
    }
  }
  for (const NameAlias& a : kNameAliases) {
    if (equal_ignoring_case(a.alias, name)) {
      return find_parameter(a.index);
    }
  }
  return nullptr;
}

std::string_view param_type_name(ParamType type) noexcept {
  switch (type) {
    case ParamType::u8:
      return "u8";
    case ParamType::u16:
      return "u16";
    case ParamType::u32:
      return "u32";
    case ParamType::i16:
      return "i16";
    case ParamType::f32:
      return "f32";
  }
  return "?";
}

std::optional<ParamType> param_type_named(std::string_view name) noexcept {
  for (const ParamType t : {ParamType::u8, ParamType::u16, ParamType::u32, ParamType::i16, ParamType::f32}) {
    if (equal_ignoring_case(param_type_name(t), name)) {
      return t;
    }
  }
  if (equal_ignoring_case(name, "float")) {
    return ParamType::f32;
  }
  return std::nullopt;
}

std::string_view param_class_name(ParamClass param_class) noexcept {
  switch (param_class) {
    case ParamClass::measured:
      return "measured";
    case ParamClass::daemon_owned:
      return "daemon-owned";
    case ParamClass::limit:
      return "limit";
    case ParamClass::zero_frame:
      return "zero frame";
    case ParamClass::tuning:
      return "tuning";
  }
  return "?";
}

std::string_view param_access_name(ParamAccess access) noexcept {
  return access == ParamAccess::read_only ? "r" : "rw";
}

std::optional<ValueRange> param_range(const ParamInfo& info, const ModelSpec& spec) noexcept {
  const Ranges& r = spec.ranges;
  switch (info.range) {
    case RangeRule::none:
      return std::nullopt;
    case RangeRule::non_negative:
      return ValueRange{0.0, std::numeric_limits<double>::infinity()};
    case RangeRule::fixed:
      return ValueRange{info.fixed_min, info.fixed_max};
    case RangeRule::velocity_signed:
      return ValueRange{-r.velocity_max, r.velocity_max};
    case RangeRule::velocity_limit:
      return ValueRange{0.0, r.velocity_max};
    case RangeRule::torque_limit:
      return ValueRange{0.0, r.torque_max};
    case RangeRule::current_signed:
      return ValueRange{-r.current_max, r.current_max};
    case RangeRule::current_limit:
      return ValueRange{0.0, r.current_max};
  }
  return std::nullopt;
}

std::string format_value(double value) {
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (std::isfinite(value) && std::trunc(value) == value && std::fabs(value) < kExactIntegers) {
    return fmt::format("{}", static_cast<std::int64_t>(value));
  }
  return fmt::format("{}", static_cast<float>(value));
}

std::string format_range(const ValueRange& range, std::string_view unit) {
  const std::string_view space = unit.empty() ? "" : " ";
  if (std::isinf(range.max)) {
    return fmt::format("≥ {}{}{}", format_value(range.min), space, unit);
  }
  return fmt::format("{} .. {}{}{}", format_value(range.min), format_value(range.max), space, unit);
}

std::string_view describe(ParamValueError error) noexcept {
  switch (error) {
    case ParamValueError::not_finite:
      return "value is not a finite number";
    case ParamValueError::not_integer:
      return "value must be a whole number for this parameter type";
    case ParamValueError::out_of_type:
      return "value does not fit the parameter type";
    case ParamValueError::out_of_range:
      return "value is outside the parameter's range for this motor model";
    case ParamValueError::not_allowed:
      return "value is not one of the parameter's allowed values";
    case ParamValueError::read_only:
      return "parameter is read-only";
  }
  return "invalid value";
}

Result<ParamBytes, ParamValueError> pack_param_value(ParamType type, double value) noexcept {
  if (!std::isfinite(value)) {
    return ParamValueError::not_finite;
  }
  switch (type) {
    case ParamType::u8:
      return pack_integer<std::uint8_t>(value);
    case ParamType::u16:
      return pack_integer<std::uint16_t>(value);
    case ParamType::u32:
      return pack_integer<std::uint32_t>(value);
    case ParamType::i16:
      return pack_integer<std::int16_t>(value);
    case ParamType::f32: {
      if (std::fabs(value) > static_cast<double>(std::numeric_limits<float>::max())) {
        return ParamValueError::out_of_type;
      }
      const auto bits = std::bit_cast<std::uint32_t>(static_cast<float>(value));
      return ParamBytes{static_cast<std::uint8_t>(bits), static_cast<std::uint8_t>(bits >> 8),
                        static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 24)};
    }
  }
  return ParamValueError::out_of_type;
}

double unpack_param_value(ParamType type, const ParamBytes& bytes) noexcept {
  const std::uint32_t raw = little_endian_u32(bytes);
  switch (type) {
    case ParamType::u8:
      return static_cast<double>(raw & 0xFFU);
    case ParamType::u16:
      return static_cast<double>(raw & 0xFFFFU);
    case ParamType::u32:
      return static_cast<double>(raw);
    case ParamType::i16:
      return static_cast<double>(static_cast<std::int16_t>(raw & 0xFFFFU));
    case ParamType::f32:
      return static_cast<double>(std::bit_cast<float>(raw));
  }
  return 0.0;
}

Result<ParamBytes, ParamValueError> pack_param_write(const ParamInfo& info, const ModelSpec& spec,
                                                     double value) noexcept {
  if (info.access == ParamAccess::read_only) {
    return ParamValueError::read_only;
  }
  if (!std::isfinite(value)) {
    return ParamValueError::not_finite;
  }
  if (!info.allowed.empty() && std::find(info.allowed.begin(), info.allowed.end(), value) == info.allowed.end()) {
    return ParamValueError::not_allowed;
  }
  if (const auto range = param_range(info, spec); range && (value < range->min || value > range->max)) {
    return ParamValueError::out_of_range;
  }
  return pack_param_value(info.type, value);
}

std::span<const ParamValueName> param_value_names(std::uint16_t index) noexcept {
  static constexpr std::array<ParamValueName, 5> kRunModes{
      {{0, "operation control (MIT)"}, {1, "PP position"}, {2, "velocity"}, {3, "current"}, {5, "CSP position"}}};
  static constexpr std::array<ParamValueName, 2> kZeroWindows{{{0, "0..2π"}, {1, "-π..π"}}};
  static constexpr std::array<ParamValueName, 2> kSwitches{{{0, "off"}, {1, "on"}}};
  const ParamInfo* info = find_parameter(index);
  if (index == param_index::run_mode) {
    return kRunModes;
  }
  if (index == param_index::zero_sta) {
    return kZeroWindows;
  }
  if (info != nullptr && info->unit == "switch") {
    return kSwitches;
  }
  return {};
}

}  // namespace robstride::protocol
