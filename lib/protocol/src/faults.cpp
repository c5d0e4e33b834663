#include "robstride/protocol/faults.hpp"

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

}  // namespace robstride::protocol
