// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace robstride::protocol {

enum class Model { rs00, rs01, rs02, rs03, rs04, rs05, rs06, el05, cybergear };

inline constexpr std::array kAllModels{Model::rs00, Model::rs01, Model::rs02, Model::rs03,     Model::rs04,
                                       Model::rs05, Model::rs06, Model::el05, Model::cybergear};

// Scaling ranges of the type-1/2/24 fields. Position, velocity, torque and
// current are symmetric (±max); Kp and Kd run from 0 to their max.
struct Ranges {
  float position_max = 0;  // rad
  float velocity_max = 0;  // rad/s
  float torque_max = 0;    // N·m
  float kp_max = 0;
  float kd_max = 0;
  float current_max = 0;  // A, for iq_ref and limit_cur

  friend bool operator==(const Ranges&, const Ranges&) = default;
};

// A motor's model and the ranges used for it: the model's manual values unless
// the configuration overrides them for that motor (old firmware, conflicting tables).
struct ModelSpec {
  Model model = Model::rs00;
  Ranges ranges;
};

// The values of the 2026-04 manuals (reference §A6.1).
Ranges manual_ranges(Model model) noexcept;
// The widest value any documented table gives each range of `model` (reference §A6.2): a
// configuration may override the manual's ranges up to these, never beyond.
Ranges widest_documented_ranges(Model model) noexcept;
ModelSpec model_spec(Model model) noexcept;

// Canonical name: "rs-00" … "rs-06", "el-05", "cybergear".
std::string_view model_name(Model model) noexcept;
// Accepts the canonical names and the common spellings ("rs03", "RS-03",
// "rs-05el", "edulite05", "xiaomi-cybergear"); case-insensitive.
std::optional<Model> model_named(std::string_view name) noexcept;

// Names for an error message listing the choices: "rs-00, rs-01, …".
std::string_view model_name_list() noexcept;

}  // namespace robstride::protocol
