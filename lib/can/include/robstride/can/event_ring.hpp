// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "robstride/can/port.hpp"

namespace robstride::can {

// Bounded FIFO of bus events owned by one port (one thread). When full the
// newest event is dropped and counted: a storm of error frames must not
// grow memory.
class EventRing {
 public:
  void push(const BusEvent& event, std::uint64_t& dropped) noexcept {
    if (count_ == events_.size()) {
      ++dropped;
      return;
    }
    events_[(head_ + count_) % events_.size()] = event;
    ++count_;
  }

  std::size_t take(std::span<BusEvent> out) noexcept {
    std::size_t n = 0;
    while (n < out.size() && count_ > 0) {
      out[n++] = events_[head_];
      head_ = (head_ + 1) % events_.size();
      --count_;
    }
    return n;
  }

  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }

 private:
  std::array<BusEvent, 64> events_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace robstride::can
