// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>

#include "robstride/protocol/codec.hpp"

namespace robstride::protocol {

std::string describe(const CodecError& error) {
  switch (error.code) {
    case CodecErrorCode::standard_id:
      return fmt::format(
          "standard 11-bit id 0x{:03X}: the RobStride private protocol uses 29-bit extended ids "
          "(MIT-protocol motors use 11-bit ids; switch them back with type 25 first)",
          error.detail);
    case CodecErrorCode::remote_frame:
      return fmt::format("remote (RTR) frame 0x{:08X}: RobStride motors neither send nor answer remote frames",
                         error.detail);
    case CodecErrorCode::wrong_dlc:
      return fmt::format("DLC {}: every RobStride frame carries 8 data bytes", error.detail);
    case CodecErrorCode::id_out_of_range:
      return fmt::format("id 0x{:X} does not fit in 29 bits", error.detail);
    case CodecErrorCode::unknown_type:
      return fmt::format(
          "communication type {} is not a documented RobStride type "
          "(documented: 0-4, 6, 7, 17, 18, 21-25)",
          error.detail);
    case CodecErrorCode::not_a_request:
      return fmt::format("communication type {} is only sent by motors, not to them", error.detail);
    case CodecErrorCode::not_a_reply:
      return fmt::format("communication type {} is only sent to motors, not by them", error.detail);
    case CodecErrorCode::bad_payload:
      return fmt::format("the payload does not match the layout of communication type {}", error.detail);
    case CodecErrorCode::bad_mode_state:
      return fmt::format("mode state {} in bits 23..22 is undefined (0 reset, 1 calibration, 2 run)", error.detail);
    case CodecErrorCode::non_finite_input:
      return "a value to encode is NaN or infinite";
    case CodecErrorCode::bad_argument:
      return fmt::format("value {} is not one of the allowed codes", error.detail);
    case CodecErrorCode::not_private:
      return "a parameter write's echo is an MIT-protocol frame: the private protocol has none";
  }
  return "unknown codec error";
}

}  // namespace robstride::protocol
