// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>

namespace robstride::core {

// E-stop and release requests as numbered events, so that an e-stop followed at once by its
// release is still applied. One word holds the number of the newest e-stop (high half) and of
// the newest release (low half); each request takes the next number. Any thread records; one
// thread (the bus thread) takes what it has not applied yet. Lock-free, allocation-free.
class EstopLedger {
 public:
  // The newest e-stop number the taking thread has applied.
  struct Applied {
    std::uint32_t estop = 0;
  };
  struct Pending {
    bool estop = false;     // an e-stop came since the last take: apply it
    bool released = false;  // the newest request is a release, after every e-stop
  };

  void record(bool estop) noexcept {
    std::uint64_t word = word_.load(std::memory_order_relaxed);
    std::uint64_t next_word = 0;
    do {
      const std::uint32_t e = high(word);
      const std::uint32_t r = low(word);
      const std::uint32_t next = (newer(r, e) ? r : e) + 1U;
      next_word = estop ? pack(next, r) : pack(e, next);
    } while (!word_.compare_exchange_weak(word, next_word, std::memory_order_acq_rel, std::memory_order_relaxed));
  }

  Pending take(Applied& applied) const noexcept {
    const std::uint64_t word = word_.load(std::memory_order_acquire);
    const std::uint32_t e = high(word);
    Pending pending{e != applied.estop, newer(low(word), e)};
    applied.estop = e;
    return pending;
  }

 private:
  static constexpr std::uint32_t high(std::uint64_t w) noexcept { return static_cast<std::uint32_t>(w >> 32U); }
  static constexpr std::uint32_t low(std::uint64_t w) noexcept { return static_cast<std::uint32_t>(w); }
  static constexpr std::uint64_t pack(std::uint32_t e, std::uint32_t r) noexcept {
    return (std::uint64_t{e} << 32U) | r;
  }
  // Wrap-safe: numbers are compared by their distance, not their size.
  static constexpr bool newer(std::uint32_t a, std::uint32_t b) noexcept {
    return static_cast<std::int32_t>(a - b) > 0;
  }

  std::atomic<std::uint64_t> word_{0};
};

}  // namespace robstride::core
