// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "robstride/protocol/can_frame.hpp"
#include "robstride/protocol/result.hpp"

namespace robstride::can {

// A frame read from a line of text, with what the line said about it.
struct TextFrame {
  protocol::CanFrame frame;
  std::optional<double> timestamp;  // seconds, when the line had "(…)"
  std::string interface;            // "can0", empty for the cansend form
  bool error_frame = false;         // the id had the CAN error flag (bit 29) set
};

// Parses one line in any of the three usual forms:
//   candump default   "  can0  02000AFD   [8]  A6 D4 80 8C 7F FF 01 40"
//   candump -L (log)  "(1700000000.000000) can0 02000AFD#A6D4808C7FFF0140"
//   cansend           "02000AFD#A6D4808C7FFF0140"
// Ids of 3 hex digits are standard, 8 digits extended. On failure the text
// says what was wrong with which part of the line.
Result<TextFrame, std::string> parse_frame_text(std::string_view line);

// The cansend form of a frame: "02000AFD#A6D4808C7FFF0140", "123#R".
std::string format_cansend(const protocol::CanFrame& frame);

}  // namespace robstride::can
