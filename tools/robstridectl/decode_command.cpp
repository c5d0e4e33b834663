// SPDX-License-Identifier: Apache-2.0
#include "decode_command.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <istream>
#include <ostream>
#include <stdexcept>

#include "message_json.hpp"
#include "robstride/can/frame_text.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/mit.hpp"

namespace robstridectl {

namespace {

namespace rp = robstride::protocol;
namespace mit = robstride::protocol::mit;
using Json = nlohmann::ordered_json;

rp::Model parse_model(const std::string& name) {
  const auto model = rp::model_named(name);
  if (!model) {
    throw std::invalid_argument(fmt::format("unknown motor model '{}'; known models: {}", name, rp::model_name_list()));
  }
  return *model;
}

class Decoder {
 public:
  Decoder(const DecodeOptions& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err) {
    if (options_.host_ids.empty()) {
      host_ids_.assign(rp::kCommonHostIds.begin(), rp::kCommonHostIds.end());
    } else {
      host_ids_ = options_.host_ids;
    }
  }

  void line(const std::string& where, const std::string& text) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      return;
    }
    const auto parsed = robstride::can::parse_frame_text(text);
    if (!parsed) {
      fail(where, text, parsed.error());
      return;
    }
    const robstride::can::TextFrame& tf = parsed.value();
    if (tf.error_frame) {
      emit(can_error_json(tf));
      return;
    }
    if (!tf.frame.extended) {
      mit_line(where, text, tf);
      return;
    }
    const rp::Direction direction = rp::guess_direction(tf.frame, host_ids_);
    const std::uint8_t motor = rp::motor_id_of(tf.frame, direction);
    if (!shown(tf.frame, motor)) {
      return;
    }
    const rp::Model model = model_for(motor);
    const rp::ModelSpec spec = rp::model_spec(model);
    const auto decoded =
        direction == rp::Direction::to_motor ? rp::decode_request(tf.frame, spec) : rp::decode_reply(tf.frame, spec);
    if (!decoded) {
      fail(where, text, rp::describe(decoded.error()));
      return;
    }
    Json j = message_to_json(decoded.value(), model);
    add_frame_fields(j, tf, model);
    emit(j);
  }

  [[nodiscard]] int exit_code() const { return failures_ == 0 ? 0 : 1; }

 private:
  // An 11-bit frame: the MIT protocol's. Which way it went, for a passive observer: on kind 0, from
  // a host id it is a status or fault reply, otherwise a command to that motor (a uid reply from the
  // motor looks the same: the command reading is shown); a parameter read with a value is a reply.
  void mit_line(const std::string& where, const std::string& text, const robstride::can::TextFrame& tf) {
    const rp::CanFrame& frame = tf.frame;
    const auto kind = static_cast<mit::IdKind>(frame.id >> 8);
    const auto low = static_cast<std::uint8_t>(frame.id & 0xFF);
    const bool from_host_id = std::find(host_ids_.begin(), host_ids_.end(), low) != host_ids_.end();
    const bool carries_value = std::any_of(frame.data.begin() + 2, frame.data.end(), [](auto b) { return b != 0; });
    const bool reply =
        (kind == mit::IdKind::special && from_host_id) || (kind == mit::IdKind::param_read && carries_value);
    const std::uint8_t motor = kind == mit::IdKind::special && from_host_id ? frame.data[0] : low;
    if (!shown(frame, motor)) {
      return;
    }
    const rp::Model model = model_for(motor);
    const rp::Ranges ranges = rp::model_spec(model).ranges;
    const auto decoded = reply ? mit::decode_reply(frame, ranges, host_ids_) : mit::decode_request(frame, ranges);
    if (!decoded) {
      fail(where, text, mit::describe(decoded.error()));
      return;
    }
    Json j = mit_message_to_json(decoded.value(), model);
    add_frame_fields(j, tf, model);
    emit(j);
  }

  [[nodiscard]] bool shown(const robstride::protocol::CanFrame& frame, std::uint8_t motor) const {
    const auto has = [](const std::vector<std::uint8_t>& list, std::uint8_t value) {
      return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
    };
    const auto type = static_cast<std::uint8_t>((frame.id >> 24) & 0x1FU);
    const bool by_id = options_.id_filters.empty() ||
                       std::any_of(options_.id_filters.begin(), options_.id_filters.end(), [&](const IdFilter& f) {
                         return ((frame.id & f.mask) == (f.id & f.mask)) != f.invert;
                       });
    return by_id && has(options_.motors, motor) &&
           (options_.types.empty() || (frame.extended && has(options_.types, type)));
  }

  rp::Model model_for(std::uint8_t motor) const {
    const auto found = options_.model_by_motor.find(motor);
    return found == options_.model_by_motor.end() ? options_.default_model : found->second;
  }

  static void add_frame_fields(Json& j, const robstride::can::TextFrame& tf, rp::Model model) {
    j["model"] = rp::model_name(model);
    j["can_id"] = tf.frame.extended ? fmt::format("{:08X}", tf.frame.id) : fmt::format("{:03X}", tf.frame.id);
    const std::string cansend = robstride::can::format_cansend(tf.frame);
    j["data"] = cansend.substr(cansend.find('#') + 1);
    if (!tf.interface.empty()) {
      j["interface"] = tf.interface;
    }
    if (tf.timestamp) {
      j["timestamp"] = *tf.timestamp;
    }
  }

  static Json can_error_json(const robstride::can::TextFrame& tf) {
    Json j;
    j["type"] = "can_error_frame";
    j["error_class"] = fmt::format("0x{:08X}", tf.frame.id);
    j["data"] = robstride::can::format_cansend(tf.frame).substr(9);
    if (!tf.interface.empty()) {
      j["interface"] = tf.interface;
    }
    return j;
  }

  void emit(const Json& j) {
    if (options_.json) {
      out_ << j.dump() << '\n';
    } else {
      out_ << json_to_text_line(j) << '\n';
    }
    out_.flush();  // live annotation of candump output: one line as each frame arrives
  }

  void fail(const std::string& where, const std::string& text, const std::string& why) {
    ++failures_;
    err_ << "robstridectl decode: " << where << ": cannot decode '" << text << "': " << why << '\n';
  }

  const DecodeOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  std::vector<std::uint8_t> host_ids_;
  int failures_ = 0;
};

}  // namespace

IdFilter parse_id_filter(const std::string& text) {
  const auto split = text.find_first_of(":~");
  const auto hex = [&](const std::string& part, std::uint32_t& value) {
    std::size_t used = 0;
    try {
      value = static_cast<std::uint32_t>(std::stoul(part, &used, 16));
    } catch (const std::exception&) {
      used = 0;
    }
    return used != 0 && used == part.size() && value <= 0x1FFFFFFFU;
  };
  IdFilter f;
  if (split == std::string::npos || !hex(text.substr(0, split), f.id) || !hex(text.substr(split + 1), f.mask)) {
    throw std::invalid_argument(fmt::format(
        "--filter '{}': use ID:MASK or ID~MASK in hex, as candump does (e.g. 02000000:1F000000 for type-2 feedback)",
        text));
  }
  f.invert = text[split] == '~';
  return f;
}

std::uint8_t parse_byte_value(const std::string& text, const char* what) {
  std::size_t used = 0;
  unsigned long value = 0;
  try {
    value = std::stoul(text, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value > 0xFF) {
    throw std::invalid_argument(fmt::format("{} '{}' is not a number from 0 to 255 (0x00 to 0xFF)", what, text));
  }
  return static_cast<std::uint8_t>(value);
}

void apply_model_option(DecodeOptions& options, const std::string& value) {
  const auto equals = value.find('=');
  if (equals == std::string::npos) {
    options.default_model = parse_model(value);
    return;
  }
  const std::uint8_t motor = parse_byte_value(value.substr(0, equals), "motor id in --model");
  options.model_by_motor[motor] = parse_model(value.substr(equals + 1));
}

int run_decode(const DecodeOptions& options, std::istream& in, std::ostream& out, std::ostream& err) {
  Decoder decoder(options, out, err);
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    decoder.line(fmt::format("line {}", number), text);
  }
  return decoder.exit_code();
}

int run_decode(const DecodeOptions& options, const std::vector<std::string>& frames, std::ostream& out,
               std::ostream& err) {
  Decoder decoder(options, out, err);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    decoder.line(fmt::format("argument {}", i + 1), frames[i]);
  }
  return decoder.exit_code();
}

}  // namespace robstridectl
