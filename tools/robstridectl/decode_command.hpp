// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "robstride/protocol/models.hpp"

namespace robstridectl {

// candump's ID:MASK (the frame passes when id & mask == ID & mask) and ID~MASK (when it does not),
// on the 29-bit (or 11-bit) identifier.
struct IdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool invert = false;
};

struct DecodeOptions {
  robstride::protocol::Model default_model = robstride::protocol::Model::rs00;
  std::map<std::uint8_t, robstride::protocol::Model> model_by_motor;
  std::vector<std::uint8_t> host_ids;  // empty: the common host ids
  bool json = false;
  // Which frames to show (each empty: all). CAN error frames always show.
  std::vector<IdFilter> id_filters;  // any one passing is enough, as in candump
  std::vector<std::uint8_t> motors;  // frames to or from these motor ids
  std::vector<std::uint8_t> types;   // these communication types (the id's bits 24..28)
};

// Parses "0200FD01:1F0000FF" or "12~FF" (hex). Throws std::invalid_argument naming the value.
IdFilter parse_id_filter(const std::string& text);

// Applies one --model value: "rs-03" (every motor) or "10=rs-03" (motor 10).
// Throws std::invalid_argument with a message naming the value and the choices.
void apply_model_option(DecodeOptions& options, const std::string& value);

// Parses "0xFD", "253" (0..255). Throws std::invalid_argument naming the value.
std::uint8_t parse_byte_value(const std::string& text, const char* what);

// Decodes each line of `in` (or each of `frames`) and writes one line per
// frame to `out`; problems go to `err` naming the line. Returns the exit code:
// 0 when every line decoded, 1 otherwise.
int run_decode(const DecodeOptions& options, std::istream& in, std::ostream& out, std::ostream& err);
int run_decode(const DecodeOptions& options, const std::vector<std::string>& frames, std::ostream& out,
               std::ostream& err);

}  // namespace robstridectl
