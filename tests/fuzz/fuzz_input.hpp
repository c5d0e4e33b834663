// SPDX-License-Identifier: Apache-2.0
// The fuzzers' input, read as a sequence of small records: past its end every byte is 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] bool empty() const { return at_ >= size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  // Any float, NaN and infinities included, from four bytes.
  float number() {
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      bits = (bits << 8) | byte();
    }
    float f = 0;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  // A value in [lo, hi] from one byte.
  float in(float lo, float hi) { return lo + (hi - lo) * static_cast<float>(byte()) / 255.0F; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace fuzz
