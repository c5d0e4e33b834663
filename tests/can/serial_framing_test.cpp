// SPDX-License-Identifier: Apache-2.0
// The USB-CAN adapter's AT framing: both identifier kinds, frames split across reads, and a stream
// with noise, cut frames and the adapter's own text in it.
#include <catch2/catch.hpp>

#include <vector>

#include "robstride/can/serial_framing.hpp"

using robstride::can::AtStreamDecoder;
using robstride::can::encode_at_frame;
using robstride::protocol::CanFrame;

namespace {

CanFrame frame(std::uint32_t id, bool extended, std::uint8_t dlc = 8) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < 8; ++i) {
    f.data[i] = i < dlc ? static_cast<std::uint8_t>(0x10 + i) : 0;
  }
  return f;
}

std::vector<std::uint8_t> bytes_of(const CanFrame& f) {
  const auto at = encode_at_frame(f);
  return {at.view().begin(), at.view().end()};
}

std::vector<CanFrame> decode_all(AtStreamDecoder& d, const std::vector<std::uint8_t>& bytes) {
  std::vector<CanFrame> out;
  d.feed(bytes, [&out](const CanFrame& f) { out.push_back(f); });
  return out;
}

}  // namespace

TEST_CASE("an extended frame is AT, id << 3 | 4 big-endian, DLC, data, CR LF") {
  // Type 3 enable of motor 1 from host 0xFD: 0x0300FD01 << 3 | 4 = 0x1807E80C.
  const auto bytes = bytes_of(frame(0x0300FD01, true));
  const std::vector<std::uint8_t> expected{'A',  'T',  0x18, 0x07, 0xE8, 0x0C, 8,    0x10, 0x11,
                                           0x12, 0x13, 0x14, 0x15, 0x16, 0x17, '\r', '\n'};
  CHECK(bytes == expected);
}

TEST_CASE("a standard frame's id is shifted by 21, and a short DLC gives a short frame") {
  const auto bytes = bytes_of(frame(0x105, false, 2));
  const std::vector<std::uint8_t> expected{'A', 'T', 0x20, 0xA0, 0x00, 0x00, 2, 0x10, 0x11, '\r', '\n'};
  CHECK(bytes == expected);
}

TEST_CASE("every kind of frame comes back as it went, one byte at a time too") {
  std::vector<CanFrame> sent{frame(0x0300FD01, true), frame(0x1FFFFFFF, true), frame(0x7FF, false),
                             frame(0x005, false, 0), frame(0x12345678 & 0x1FFFFFFF, true, 3)};
  sent.back().remote = true;
  std::vector<std::uint8_t> stream;
  for (const auto& f : sent) {
    const auto b = bytes_of(f);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  AtStreamDecoder whole;
  CHECK(decode_all(whole, stream) == sent);
  AtStreamDecoder split;
  std::vector<CanFrame> got;
  for (const std::uint8_t b : stream) {
    const auto some = decode_all(split, {b});
    got.insert(got.end(), some.begin(), some.end());
  }
  CHECK(got == sent);
  CHECK(split.skipped_bytes() == 0);
}

TEST_CASE("noise, a cut frame and the adapter's text are skipped, the frames after them decode") {
  const auto good = bytes_of(frame(0x0200FD01, true));
  std::vector<std::uint8_t> stream{'O', 'K', '\r', '\n', 0x00, 0xFF, 'A'};  // text, noise, a lone 'A'
  stream.insert(stream.end(), good.begin(), good.begin() + 9);              // a frame cut by a replug
  stream.insert(stream.end(), {'A', 'T', 0, 0, 0, 0, 9});                   // DLC 9: no frame
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), good.begin(), good.end() - 1);  // CR without LF, then the next frame
  stream.push_back('X');
  stream.insert(stream.end(), good.begin(), good.end());
  AtStreamDecoder d;
  const auto frames = decode_all(d, stream);
  REQUIRE(frames.size() == 2);
  CHECK(frames[0] == frame(0x0200FD01, true));
  CHECK(frames[1] == frame(0x0200FD01, true));
  CHECK(d.skipped_bytes() > 0);
}

TEST_CASE("data that spells AT inside a frame does not start another") {
  CanFrame f = frame(0x0300FD01, true);
  f.data = {'A', 'T', 0, 0, 0, 0, 2, '\r'};
  AtStreamDecoder d;
  const auto frames = decode_all(d, bytes_of(f));
  REQUIRE(frames.size() == 1);
  CHECK(frames[0] == f);
}

TEST_CASE("reset drops a partial frame: the next bytes start afresh") {
  const auto good = bytes_of(frame(0x0200FD01, true));
  AtStreamDecoder d;
  CHECK(decode_all(d, {good.begin(), good.begin() + 10}).empty());
  d.reset();
  const auto frames = decode_all(d, good);
  REQUIRE(frames.size() == 1);
}
