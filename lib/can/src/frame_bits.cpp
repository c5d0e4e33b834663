// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/frame_bits.hpp"

#include <array>

namespace robstride::can {

namespace {

// The stuffed part of a frame, SOF through CRC: at most 118 bits.
class BitString {
 public:
  void push(std::uint32_t value, unsigned width) noexcept {
    for (unsigned i = width; i-- > 0;) {
      bits_[size_++] = ((value >> i) & 1U) != 0U;
    }
  }

  [[nodiscard]] std::uint16_t crc15() const noexcept {
    std::uint16_t crc = 0;
    for (unsigned i = 0; i < size_; ++i) {
      const bool next = bits_[i] != (((crc >> 14) & 1U) != 0U);
      crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
      if (next) {
        crc ^= 0x4599;
      }
    }
    return crc;
  }

  [[nodiscard]] unsigned stuff_bits() const noexcept {
    unsigned stuffed = 0;
    unsigned run = 0;
    bool last = false;
    for (unsigned i = 0; i < size_; ++i) {
      if (i > 0 && bits_[i] == last) {
        ++run;
      } else {
        run = 1;
        last = bits_[i];
      }
      if (run == 5) {
        // The inserted bit is the complement and starts a new run.
        ++stuffed;
        last = !last;
        run = 1;
      }
    }
    return stuffed;
  }

  [[nodiscard]] unsigned size() const noexcept { return size_; }

 private:
  std::array<bool, 128> bits_{};
  unsigned size_ = 0;
};

// CRC delimiter, ACK slot, ACK delimiter, end of frame (7), intermission (3).
constexpr unsigned kTrailerBits = 1 + 1 + 1 + 7 + 3;

}  // namespace

unsigned frame_bits(const protocol::CanFrame& frame) noexcept {
  BitString bits;
  const unsigned dlc = frame.dlc > 8 ? 8U : frame.dlc;
  const unsigned data_bytes = frame.remote ? 0U : dlc;
  bits.push(0, 1);  // SOF (dominant)
  if (frame.extended) {
    bits.push((frame.id >> 18) & 0x7FF, 11);
    bits.push(1, 1);  // SRR (recessive)
    bits.push(1, 1);  // IDE (recessive: extended)
    bits.push(frame.id & 0x3FFFF, 18);
    bits.push(frame.remote ? 1 : 0, 1);  // RTR
    bits.push(0, 2);                     // r1, r0
  } else {
    bits.push(frame.id & 0x7FF, 11);
    bits.push(frame.remote ? 1 : 0, 1);  // RTR
    bits.push(0, 1);                     // IDE (dominant: standard)
    bits.push(0, 1);                     // r0
  }
  bits.push(frame.dlc & 0xFU, 4);
  for (unsigned i = 0; i < data_bytes; ++i) {
    bits.push(frame.data[i], 8);
  }
  bits.push(bits.crc15(), 15);
  return bits.size() + bits.stuff_bits() + kTrailerBits;
}

std::int64_t frame_duration_ns(const protocol::CanFrame& frame, std::uint32_t bitrate) noexcept {
  return static_cast<std::int64_t>(frame_bits(frame)) * 1'000'000'000 / static_cast<std::int64_t>(bitrate);
}

}  // namespace robstride::can
