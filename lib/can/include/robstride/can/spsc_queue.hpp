// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic_queue/atomic_queue.h>

#include <cstddef>
#include <utility>

namespace robstride::can {

// A bounded single-producer / single-consumer queue over Debian's atomic_queue
// (acquire/release per slot, so ThreadSanitizer can check its users). The
// library's run-time-sized queue holds at least 4096 slots whatever it is asked
// for (its index shuffling needs them): fine for small frames, too much for
// large values — FixedSpscQueue is for those. `capacity` is the bound the
// producer sees.
template <typename T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity)
      : queue_(static_cast<unsigned>(capacity)), capacity_(static_cast<unsigned>(capacity)) {}

  bool try_push(const T& value) noexcept {
    if (queue_.was_size() >= capacity_) {
      return false;
    }
    return queue_.try_push(T(value));
  }

  bool try_pop(T& out) noexcept { return queue_.try_pop(out); }
  [[nodiscard]] bool empty() const noexcept { return queue_.was_empty(); }

 private:
  atomic_queue::AtomicQueueB2<T, std::allocator<T>, true, false, true> queue_;
  unsigned capacity_;
};

// The same with its capacity fixed at compile time: exactly `Capacity` slots
// (no shuffling: one producer and one consumer do not contend), held inline.
template <typename T, unsigned Capacity>
class FixedSpscQueue {
  // The ring's index wraps with the unsigned counters only when the size divides 2^32.
  static_assert(Capacity > 0 && (Capacity & (Capacity - 1)) == 0, "a power of two");

 public:
  bool try_push(const T& value) noexcept { return queue_.try_push(T(value)); }
  // Takes `value` only when it returns true.
  bool try_push(T&& value) noexcept { return queue_.try_push(std::move(value)); }
  bool try_pop(T& out) noexcept { return queue_.try_pop(out); }
  [[nodiscard]] bool empty() const noexcept { return queue_.was_empty(); }

 private:
  atomic_queue::AtomicQueue2<T, Capacity, false, true, false, true> queue_;
};

}  // namespace robstride::can
