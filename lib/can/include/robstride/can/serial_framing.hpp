// SPDX-License-Identifier: Apache-2.0
// RobStride's USB-CAN adapter (CH340/CH341, /dev/ttyUSB*, 921600 baud, raw 8N1) frames each CAN
// frame as "AT" + the 4-byte big-endian identifier register + DLC + data + CR LF (reference §A13).
// The register is the bxCAN mailbox's: extended id << 3 | IDE (0x04), or standard id << 21; bit 1
// is RTR. Pure: no I/O, no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "robstride/protocol/can_frame.hpp"

namespace robstride::can {

inline constexpr std::size_t kAtFrameMaxBytes = 2 + 4 + 1 + 8 + 2;

struct AtFrameBytes {
  std::array<std::uint8_t, kAtFrameMaxBytes> bytes{};
  std::size_t size = 0;
  [[nodiscard]] std::span<const std::uint8_t> view() const noexcept { return {bytes.data(), size}; }
};

// The adapter's bytes for `frame` (its DLC clamped to 8).
AtFrameBytes encode_at_frame(const protocol::CanFrame& frame) noexcept;

// Turns the adapter's byte stream back into frames. Bytes that are not part of a well-formed frame
// (line noise, a frame cut by a replug, the adapter's own text) are skipped until the next "AT"
// that starts one; a frame split across reads is completed by the next feed.
class AtStreamDecoder {
 public:
  // Feeds `bytes`; calls `on_frame(const protocol::CanFrame&)` for each frame completed.
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) noexcept {
    for (const std::uint8_t b : bytes) {
      push(b);
      while (const auto* frame = take()) {
        on_frame(*frame);
      }
    }
  }
  // Drops a partial frame (the device went away): what comes next starts afresh.
  void reset() noexcept { size_ = 0; }
  // Bytes skipped so far because they started no frame.
  [[nodiscard]] std::uint64_t skipped_bytes() const noexcept { return skipped_; }

 private:
  void push(std::uint8_t b) noexcept;
  // The frame at the start of the buffer when it is complete, after dropping what cannot start one.
  const protocol::CanFrame* take() noexcept;
  void drop(std::size_t count) noexcept;

  std::array<std::uint8_t, kAtFrameMaxBytes> buffer_{};
  std::size_t size_ = 0;
  protocol::CanFrame frame_{};
  std::uint64_t skipped_ = 0;
};

}  // namespace robstride::can
