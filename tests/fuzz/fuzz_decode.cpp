// SPDX-License-Identifier: Apache-2.0
// Feeds arbitrary bytes to the frame decoders (both protocols) and the text parser. Beyond
// "no crash, no UB" it checks one property: whatever decodes re-encodes to a
// frame that decodes to the same kind of message.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "robstride/can/frame_text.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/mit.hpp"

namespace rp = robstride::protocol;

namespace {

void check_reencodes(const rp::DecodeResult& decoded, const rp::ModelSpec& spec, rp::Direction direction) {
  if (!decoded.ok()) {
    return;
  }
  const auto frame = rp::encode(decoded.value(), spec.ranges);
  if (!frame.ok()) {
    __builtin_trap();
  }
  const auto again = direction == rp::Direction::to_motor ? rp::decode_request(frame.value(), spec)
                                                          : rp::decode_reply(frame.value(), spec);
  if (!again.ok() || again.value().index() != decoded.value().index()) {
    __builtin_trap();
  }
}

void check_mit_reencodes(const rp::mit::DecodeResult& decoded, const rp::Ranges& ranges, bool request) {
  if (!decoded.ok()) {
    return;
  }
  const auto frame = rp::mit::encode(decoded.value(), ranges);
  if (!frame.ok() || frame.value().extended) {
    __builtin_trap();
  }
  const auto again = request ? rp::mit::decode_request(frame.value(), ranges)
                             : rp::mit::decode_reply(frame.value(), ranges, rp::kCommonHostIds);
  if (!again.ok() || again.value().index() != decoded.value().index()) {
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= 15) {
    rp::CanFrame frame;
    std::memcpy(&frame.id, data, 4);
    frame.extended = (data[4] & 1U) != 0;
    frame.remote = (data[4] & 2U) != 0;
    frame.dlc = data[5];
    std::memcpy(frame.data.data(), data + 6, 8);
    const rp::Model model = rp::kAllModels[data[14] % rp::kAllModels.size()];
    const rp::ModelSpec spec = rp::model_spec(model);
    check_reencodes(rp::decode_request(frame, spec), spec, rp::Direction::to_motor);
    check_reencodes(rp::decode_reply(frame, spec), spec, rp::Direction::to_host);
    check_mit_reencodes(rp::mit::decode_request(frame, spec.ranges), spec.ranges, true);
    check_mit_reencodes(rp::mit::decode_reply(frame, spec.ranges, rp::kCommonHostIds), spec.ranges, false);
    const auto direction = rp::guess_direction(frame, rp::kCommonHostIds);
    static_cast<void>(rp::motor_id_of(frame, direction));
  }
  const auto text = robstride::can::parse_frame_text(std::string_view(reinterpret_cast<const char*>(data), size));
  if (text.ok()) {
    const auto& f = text.value().frame;
    if (f.dlc > 8 || (f.extended && f.id > rp::kMaxExtendedId) || (!f.extended && f.id > rp::kMaxStandardId)) {
      __builtin_trap();
    }
  }
  return 0;
}
