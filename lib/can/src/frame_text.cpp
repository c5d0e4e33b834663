// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/frame_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <vector>

namespace robstride::can {

namespace {

using protocol::CanFrame;
using ParseResult = Result<TextFrame, std::string>;

constexpr std::uint32_t kErrorFlag = 0x20000000;

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) {
      ++i;
    }
    const std::size_t start = i;
    while (i < text.size() && !(text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) {
      ++i;
    }
    if (i > start) {
      tokens.push_back(text.substr(start, i - start));
    }
  }
  return tokens;
}

std::optional<std::uint32_t> parse_hex(std::string_view text) {
  std::uint32_t value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, 16);
  if (text.empty() || ec != std::errc{} || ptr != end) {
    return std::nullopt;
  }
  return value;
}

// Fills id, extended and error flag from a 3- or 8-digit hex id.
std::optional<std::string> parse_id(std::string_view text, TextFrame& out) {
  const auto value = parse_hex(text);
  if (!value || (text.size() != 3 && text.size() != 8)) {
    return fmt::format("CAN id '{}' must be 3 hex digits (standard) or 8 hex digits (extended)", text);
  }
  if (text.size() == 3) {
    if (*value > protocol::kMaxStandardId) {
      return fmt::format("standard CAN id '{}' is above 7FF", text);
    }
    out.frame.id = *value;
    out.frame.extended = false;
    return std::nullopt;
  }
  out.error_frame = (*value & kErrorFlag) != 0;
  out.frame.id = *value & protocol::kMaxExtendedId;
  out.frame.extended = true;
  return std::nullopt;
}

std::optional<std::string> parse_byte(std::string_view text, std::uint8_t& out) {
  const auto value = parse_hex(text);
  if (text.size() != 2 || !value) {
    return fmt::format("data byte '{}' must be two hex digits", text);
  }
  out = static_cast<std::uint8_t>(*value);
  return std::nullopt;
}

// "ID#DATA", "ID#R", "ID#R5"; DATA may separate bytes with '.'.
std::optional<std::string> parse_compact(std::string_view text, TextFrame& out) {
  const auto hash = text.find('#');
  if (hash == std::string_view::npos) {
    return fmt::format("'{}' is not ID#DATA", text);
  }
  if (auto error = parse_id(text.substr(0, hash), out)) {
    return error;
  }
  std::string_view data = text.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {
    return std::string{"CAN FD frame (##): RobStride motors use classic CAN"};
  }
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    out.frame.remote = true;
    out.frame.dlc = 0;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      out.frame.dlc = static_cast<std::uint8_t>(data[1] - '0');
    } else if (data.size() != 1) {
      return fmt::format("remote frame '{}' must be ID#R or ID#R<0-8>", text);
    }
    return std::nullopt;
  }
  const auto digits =
      static_cast<std::size_t>(std::count_if(data.begin(), data.end(), [](char c) { return c != '.'; }));
  if (digits > 16) {
    return fmt::format("'{}' has {} hex digits of data; a classic CAN frame carries at most 8 bytes (16 digits)", data,
                       digits);
  }
  std::uint8_t count = 0;
  std::size_t i = 0;
  while (i < data.size()) {
    if (data[i] == '.') {
      ++i;
      continue;
    }
    if (auto error = parse_byte(data.substr(i, 2), out.frame.data[count])) {
      return error;
    }
    ++count;
    i += 2;
  }
  out.frame.dlc = count;
  return std::nullopt;
}

// "ID [N] B0 B1 …" or "ID [N] remote request", after the interface.
std::optional<std::string> parse_spaced(const std::vector<std::string_view>& tokens, std::size_t i, TextFrame& out) {
  if (auto error = parse_id(tokens[i], out)) {
    return error;
  }
  const std::string_view dlc_token = tokens[i + 1];
  if (dlc_token.size() < 3 || dlc_token.front() != '[' || dlc_token.back() != ']') {
    return fmt::format("'{}' is not a data length like [8]", dlc_token);
  }
  const std::string_view dlc_text = dlc_token.substr(1, dlc_token.size() - 2);
  if (dlc_text.size() != 1 || dlc_text[0] < '0' || dlc_text[0] > '8') {
    return fmt::format("data length '{}' must be 0 to 8 (CAN FD lengths like [08] are not RobStride frames)",
                       dlc_token);
  }
  out.frame.dlc = static_cast<std::uint8_t>(dlc_text[0] - '0');
  std::size_t next = i + 2;
  if (next < tokens.size() && tokens[next] == "remote") {
    out.frame.remote = true;
    return std::nullopt;
  }
  for (std::uint8_t b = 0; b < out.frame.dlc; ++b, ++next) {
    if (next >= tokens.size()) {
      return fmt::format("data length [{}] but only {} data bytes", out.frame.dlc, b);
    }
    if (auto error = parse_byte(tokens[next], out.frame.data[b])) {
      return error;
    }
  }
  // candump -a appends the payload as quoted ASCII; nothing else may follow.
  if (next < tokens.size() && tokens[next].front() != '\'') {
    return fmt::format("unexpected '{}' after {} data bytes", tokens[next], out.frame.dlc);
  }
  return std::nullopt;
}

std::optional<std::string> parse_timestamp(std::string_view token, TextFrame& out) {
  const std::string_view inner = token.substr(1, token.size() - 2);
  double seconds = 0;
  const auto [ptr, ec] = std::from_chars(inner.data(), inner.data() + inner.size(), seconds);
  if (inner.empty() || ec != std::errc{} || ptr != inner.data() + inner.size()) {
    return fmt::format("timestamp '{}' is not (seconds.micros)", token);
  }
  out.timestamp = seconds;
  return std::nullopt;
}

bool is_direction_flag(std::string_view token) { return token == "T" || token == "R"; }

}  // namespace

ParseResult parse_frame_text(std::string_view line) {
  const auto tokens = split_whitespace(line);
  if (tokens.empty()) {
    return std::string{"empty line"};
  }
  TextFrame out;
  std::size_t i = 0;
  if (tokens[0].size() >= 2 && tokens[0].front() == '(' && tokens[0].back() == ')') {
    if (auto error = parse_timestamp(tokens[0], out)) {
      return *error;
    }
    ++i;
  }
  const std::size_t left = tokens.size() - i;
  std::optional<std::string> error;
  if (left == 1 && tokens[i].find('#') != std::string_view::npos) {
    error = parse_compact(tokens[i], out);
  } else if ((left == 2 || (left == 3 && is_direction_flag(tokens[i + 2]))) &&
             tokens[i + 1].find('#') != std::string_view::npos) {
    out.interface = std::string{tokens[i]};
    error = parse_compact(tokens[i + 1], out);
  } else if (left >= 3) {
    out.interface = std::string{tokens[i]};
    ++i;
    // candump -x inserts "TX|RX <flags> <flags>" before the id.
    if ((tokens[i] == "TX" || tokens[i] == "RX") && tokens.size() - i >= 5) {
      i += 3;
    }
    if (tokens.size() - i < 2) {
      return std::string{"expected 'ID [N] bytes' after the interface"};
    }
    error = parse_spaced(tokens, i, out);
  } else {
    return std::string{"not a CAN frame: expected ID#DATA, '(time) iface ID#DATA' or 'iface ID [N] bytes'"};
  }
  if (error) {
    return *error;
  }
  return out;
}

std::string format_cansend(const CanFrame& frame) {
  std::string out = frame.extended ? fmt::format("{:08X}#", frame.id) : fmt::format("{:03X}#", frame.id);
  if (frame.remote) {
    out += 'R';
    return out;
  }
  for (std::uint8_t i = 0; i < frame.dlc && i < frame.data.size(); ++i) {
    out += fmt::format("{:02X}", frame.data[i]);
  }
  return out;
}

}  // namespace robstride::can
