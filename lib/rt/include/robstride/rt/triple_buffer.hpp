// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace robstride::rt {

// Hands the newest value of T from one writer thread to one reader thread.
// Neither side ever waits or allocates; the reader always gets a whole value
// that the writer finished, and the latest one wins. Used for the setpoint
// mailbox of each motor (DDS thread → bus thread) and the state snapshot of
// each bus (bus thread → publisher).
template <typename T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "values cross threads by copy");

 public:
  // Writer: the slot to fill, then publish().
  T& write_slot() noexcept { return slots_[back_]; }
  // True when the reader had not yet taken the value this one replaces.
  bool publish() noexcept {
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
    return (previous & kFresh) != 0;
  }
  bool write(const T& value) noexcept {
    write_slot() = value;
    return publish();
  }

  // Reader: true when a value newer than the last read was published; the
  // value is then in read_slot().
  bool update() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) {
      return false;
    }
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    return true;
  }
  [[nodiscard]] const T& read_slot() const noexcept { return slots_[front_]; }
  // Reader: whether update() would find a newer value, without taking it.
  [[nodiscard]] bool has_fresh() const noexcept { return (middle_.load(std::memory_order_relaxed) & kFresh) != 0; }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndex = 0x3;

  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                // writer's
  std::atomic<std::uint8_t> middle_{1};  // shared: index | kFresh
  std::uint8_t front_ = 2;               // reader's
};

}  // namespace robstride::rt
