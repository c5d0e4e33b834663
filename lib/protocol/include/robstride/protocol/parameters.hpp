// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "robstride/protocol/firmware.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::protocol {

// How a parameter's value sits in bytes 4..7 of a type-17/18 frame (little-endian).
enum class ParamType : std::uint8_t { u8, u16, u32, i16, f32 };

enum class ParamAccess : std::uint8_t { read_only, read_write };

// Where a parameter's valid range comes from: fixed numbers, or the motor
// model's scaling ranges (which differ per model and per override).
enum class RangeRule : std::uint8_t {
  none,             // no documented range (measured values, enumerations, offsets)
  non_negative,     // gains and accelerations: no documented maximum, and a negative one makes a loop unstable
  fixed,            // [fixed_min, fixed_max]
  velocity_signed,  // ±velocity_max
  velocity_limit,   // 0..velocity_max
  torque_limit,     // 0..torque_max
  current_signed,   // ±current_max
  current_limit,    // 0..current_max
};

// Who may write a parameter and how the daemon guards it (docs/safety.md).
enum class ParamClass : std::uint8_t {
  measured,      // read-only values the motor measures
  daemon_owned,  // set by the daemon from its config or from setpoints: run_mode, the refs, canTimeout
  limit,         // bounds the firmware's own loops: written only inside the configured limits, re-asserted
  zero_frame,    // moves the position frame the limits are expressed in: only while the motor is disabled
  tuning,        // gains, filters, switches: checked against the model's ranges
};

std::string_view param_class_name(ParamClass param_class) noexcept;

struct ParamInfo {
  std::uint16_t index;
  std::string_view name;
  ParamType type;
  ParamAccess access;
  std::string_view unit;
  RangeRule range;
  double fixed_min;
  double fixed_max;
  std::span<const double> allowed;  // non-empty: the only valid values (enumerations)
  std::string_view default_text;
  std::string_view description;
  bool cybergear_only;
  ParamClass param_class;
};

struct ValueRange {
  double min;
  double max;
};

// Every entry of the 0x7005..0x702E "protocol" table (manual §4.1.13), in index order.
std::span<const ParamInfo> parameter_table() noexcept;

const ParamInfo* find_parameter(std::uint16_t index) noexcept;
// Case-insensitive; also accepts the spellings other tools print
// ("cur_filter_gain", "mechpos", "vbus").
const ParamInfo* find_parameter(std::string_view name) noexcept;

// What the values of an enum or switch parameter mean ("5": "CSP position"); empty for numbers.
struct ParamValueName {
  double value;
  std::string_view name;
};
std::span<const ParamValueName> param_value_names(std::uint16_t index) noexcept;

std::string_view param_type_name(ParamType type) noexcept;  // "u8", "u16", "u32", "i16", "f32"
std::optional<ParamType> param_type_named(std::string_view name) noexcept;
std::string_view param_access_name(ParamAccess access) noexcept;  // "r", "rw"

// The range that applies to `info` on a motor with `spec`, if it has one.
std::optional<ValueRange> param_range(const ParamInfo& info, const ModelSpec& spec) noexcept;
// "0 .. 14 N·m", or "≥ 0" for a range with no upper end.
std::string format_range(const ValueRange& range, std::string_view unit);
// A parameter value as a person reads it: a whole number without a fraction, anything else at
// the f32 precision every parameter has ("0.17", not "0.17000000178813934").
std::string format_value(double value);

enum class ParamValueError : std::uint8_t {
  not_finite,    // NaN or infinity
  not_integer,   // fractional value for an integer type
  out_of_type,   // does not fit the type (e.g. 300 for u8)
  out_of_range,  // outside the parameter's documented range
  not_allowed,   // not one of the enumerated values
  read_only,     // the parameter cannot be written
};

std::string_view describe(ParamValueError error) noexcept;

using ParamBytes = std::array<std::uint8_t, 4>;

// Packs `value` as `type` into the 4 value bytes (unused bytes 0).
Result<ParamBytes, ParamValueError> pack_param_value(ParamType type, double value) noexcept;
// Reads a value of `type` from the 4 value bytes; every bit pattern has a value.
double unpack_param_value(ParamType type, const ParamBytes& bytes) noexcept;

// Checks that `value` may be written to `info` on a motor with `spec`, then packs it.
Result<ParamBytes, ParamValueError> pack_param_write(const ParamInfo& info, const ModelSpec& spec,
                                                     double value) noexcept;

}  // namespace robstride::protocol
