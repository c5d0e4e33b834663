// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/faults.hpp"

#include <algorithm>

namespace robstride::protocol {

std::string_view fault_word_bit_name(unsigned bit, Model model) noexcept {
  if (model == Model::cybergear && bit >= 8 && bit <= 15) {
    return "overload";
  }
  switch (bit) {
    case 0:
      return "over_temperature";
    case 1:
      return "gate_driver";
    case 2:
      return "under_voltage";
    case 3:
      return "over_voltage";
    case 4:
      return "phase_b_over_current";
    case 5:
      return "phase_c_over_current";
    case 7:
      return "uncalibrated";
    case 8:
      return "hardware_id";
    case 9:
      return "position_init";
    case 14:
      return "stall_overload";
    case 16:
      return "phase_a_over_current";
    default:
      return "";
  }
}

std::string_view warning_word_bit_name(unsigned bit) noexcept { return bit == 0 ? "over_temperature_warning" : ""; }

namespace {

bool listed(std::string_view out, std::string_view name) {
  std::size_t start = 0;
  while (start <= out.size()) {
    const std::size_t end = std::min(out.find(", ", start), out.size());
    if (out.substr(start, end - start) == name) {
      return true;
    }
    start = end + 2;
  }
  return false;
}

// The type-2 bits and the fault word often report the same fault (over-temperature in both): one
// name per fault, where it first appears.
void append(std::string& out, std::string_view name) {
  if (listed(out, name)) {
    return;
  }
  if (!out.empty()) {
    out += ", ";
  }
  out += name;
}

std::string word_bit_text(unsigned bit, Model model) {
  const std::string_view name = fault_word_bit_name(bit, model);
  return name.empty() ? "fault_bit_" + std::to_string(bit) : std::string(name);
}

}  // namespace

std::string fault_names(std::uint8_t bits, std::uint32_t word, Model model) {
  std::string out;
  for_each_feedback_fault(bits, model, [&out](std::string_view name) { append(out, name); });
  for (unsigned bit = 0; bit < 32; ++bit) {
    if (((word >> bit) & 1U) != 0U) {
      append(out, word_bit_text(bit, model));
    }
  }
  return out;
}

// One name when both series agree, "rs/cybergear" when they differ.
std::string either(std::string rs, const std::string& cybergear) {
  if (rs != cybergear) {
    rs += '/';
    rs += cybergear;
  }
  return rs;
}

std::string fault_names_any_model(std::uint8_t bits, std::uint32_t word) {
  std::string out;
  for (unsigned bit = 0; bit < 6; ++bit) {
    if (((static_cast<unsigned>(bits) >> bit) & 1U) == 0U) {
      continue;
    }
    const auto one = static_cast<std::uint8_t>(1U << bit);
    append(out, either(fault_names(one, 0, Model::rs00), fault_names(one, 0, Model::cybergear)));
  }
  for (unsigned bit = 0; bit < 32; ++bit) {
    if (((word >> bit) & 1U) != 0U) {
      append(out, either(word_bit_text(bit, Model::rs00), word_bit_text(bit, Model::cybergear)));
    }
  }
  return out;
}

}  // namespace robstride::protocol
