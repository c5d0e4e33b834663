// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/serial_framing.hpp"

#include <algorithm>

namespace robstride::can {

namespace {

constexpr std::uint8_t kA = 'A';
constexpr std::uint8_t kT = 'T';
constexpr std::uint8_t kCr = '\r';
constexpr std::uint8_t kLf = '\n';
constexpr std::size_t kHeaderBytes = 7;  // "AT", the register, the DLC
constexpr std::uint32_t kIde = 0x04;
constexpr std::uint32_t kRtr = 0x02;
constexpr unsigned kExtendedShift = 3;
constexpr unsigned kStandardShift = 21;

}  // namespace

AtFrameBytes encode_at_frame(const protocol::CanFrame& frame) noexcept {
  AtFrameBytes out;
  const std::uint32_t reg = (frame.extended ? ((frame.id & protocol::kMaxExtendedId) << kExtendedShift) | kIde
                                            : (frame.id & protocol::kMaxStandardId) << kStandardShift) |
                            (frame.remote ? kRtr : 0U);
  const auto dlc = std::min<std::uint8_t>(frame.dlc, 8);
  auto& b = out.bytes;
  b[0] = kA;
  b[1] = kT;
  for (std::size_t i = 0; i < 4; ++i) {
    b[2 + i] = static_cast<std::uint8_t>(reg >> (24 - 8 * i));
  }
  b[6] = dlc;
  std::copy_n(frame.data.begin(), dlc, b.begin() + kHeaderBytes);
  b[kHeaderBytes + dlc] = kCr;
  b[kHeaderBytes + dlc + 1] = kLf;
  out.size = kHeaderBytes + dlc + 2;
  return out;
}

void AtStreamDecoder::push(std::uint8_t b) noexcept {
  if (size_ == buffer_.size()) {
    drop(1);  // cannot happen after take(), which never leaves a full frame's worth undecided
    ++skipped_;
  }
  buffer_[size_++] = b;
}

void AtStreamDecoder::drop(std::size_t count) noexcept {
  std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(count), buffer_.begin() + static_cast<std::ptrdiff_t>(size_),
            buffer_.begin());
  size_ -= count;
}

const protocol::CanFrame* AtStreamDecoder::take() noexcept {
  while (size_ > 0) {
    const bool starts =
        buffer_[0] == kA && (size_ < 2 || buffer_[1] == kT) && (size_ < kHeaderBytes || buffer_[6] <= 8);
    if (!starts) {
      drop(1);
      ++skipped_;
      continue;
    }
    if (size_ < kHeaderBytes) {
      return nullptr;
    }
    const std::size_t dlc = buffer_[6];
    const std::size_t need = kHeaderBytes + dlc + 2;
    if (size_ < need) {
      return nullptr;
    }
    if (buffer_[need - 2] != kCr || buffer_[need - 1] != kLf) {
      drop(1);
      ++skipped_;
      continue;
    }
    std::uint32_t reg = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      reg = (reg << 8) | buffer_[2 + i];
    }
    frame_ = protocol::CanFrame{};
    frame_.extended = (reg & kIde) != 0;
    frame_.remote = (reg & kRtr) != 0;
    frame_.id = frame_.extended ? (reg >> kExtendedShift) & protocol::kMaxExtendedId
                                : (reg >> kStandardShift) & protocol::kMaxStandardId;
    frame_.dlc = static_cast<std::uint8_t>(dlc);
    std::copy_n(buffer_.begin() + kHeaderBytes, dlc, frame_.data.begin());
    drop(need);
    return &frame_;
  }
  return nullptr;
}

}  // namespace robstride::can
