// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "robstride/protocol/models.hpp"

namespace robstride::protocol {

// The six fault bits of a type-2/24 identifier (bits 16..21), as bit 0..5 here.
namespace feedback_fault {
inline constexpr std::uint8_t under_voltage = 1U << 0;
inline constexpr std::uint8_t over_current = 1U << 1;
inline constexpr std::uint8_t over_temperature = 1U << 2;
inline constexpr std::uint8_t encoder = 1U << 3;
// RS series: stall / locked-rotor overload. CyberGear: HALL encoder fault.
inline constexpr std::uint8_t stall = 1U << 4;
inline constexpr std::uint8_t uncalibrated = 1U << 5;
inline constexpr std::uint8_t all = 0x3F;
// Not a type-2 bit: an MIT-protocol status reply says only that a fault is present; its fault word
// (FaultStatus) says which.
inline constexpr std::uint8_t mit_fault_flag = 1U << 6;
}  // namespace feedback_fault

// Calls `visit(name)` for each set bit of a type-2/24 fault field, in bit order.
template <typename Visitor>
void for_each_feedback_fault(std::uint8_t bits, Model model, Visitor&& visit) {
  static constexpr std::string_view kNames[] = {"under_voltage", "over_current", "over_temperature", "encoder",
                                                "stall",         "uncalibrated", "fault_flag"};
  for (unsigned bit = 0; bit < 7; ++bit) {
    if (((static_cast<unsigned>(bits) >> bit) & 1U) != 0U) {
      visit(bit == 4 && model == Model::cybergear ? std::string_view{"hall_encoder"} : kNames[bit]);
    }
  }
}

// Name of bit `bit` of the 32-bit type-21 fault word, or "" when undocumented.
// Bit 3 is over-voltage per the manual's table; the official MIT sample calls it
// a magnetic-encoder fault (reference, open question 17).
std::string_view fault_word_bit_name(unsigned bit, Model model) noexcept;
// Name of bit `bit` of the 32-bit type-21 warning word, or "" when undocumented.
std::string_view warning_word_bit_name(unsigned bit) noexcept;

// Calls `visit(name)` for each set bit; undocumented bits are named "fault_bit_N" /
// "warning_bit_N" through `visit_unknown(bit)`.
template <typename Visitor, typename UnknownVisitor>
void for_each_word_bit(std::uint32_t word, bool warning, Model model, Visitor&& visit, UnknownVisitor&& visit_unknown) {
  for (unsigned bit = 0; bit < 32; ++bit) {
    if (((word >> bit) & 1U) != 0U) {
      const std::string_view name = warning ? warning_word_bit_name(bit) : fault_word_bit_name(bit, model);
      if (name.empty()) {
        visit_unknown(bit);
      } else {
        visit(name);
      }
    }
  }
}

// The names of every set bit of a type-2/24 fault field and a type-21 fault word for `model`,
// comma-separated ("" when none); undocumented word bits as fault_bit_N.
std::string fault_names(std::uint8_t bits, std::uint32_t word, Model model);
// The same for a motor of unknown model: a bit that means one thing on the RS series and another
// on the CyberGear is named both ways, "stall/hall_encoder".
std::string fault_names_any_model(std::uint8_t bits, std::uint32_t word);

}  // namespace robstride::protocol
