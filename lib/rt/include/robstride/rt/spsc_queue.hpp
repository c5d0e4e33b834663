// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <readerwriterqueue/readerwriterqueue.h>

#include <bit>
#include <cstddef>
#include <utility>

namespace robstride::rt {

// A bounded single-producer / single-consumer queue over Debian's moodycamel
// ReaderWriterQueue, whose try_enqueue / try_dequeue are wait-free and never
// allocate (the storage is reserved at construction). Wait-free matters here:
// one side is often a SCHED_FIFO bus thread and the other a normal thread, and
// a queue whose operations wait for each other (atomic_queue's do: a pop spins
// until a push that has claimed its slot completes) lets a preempted normal
// thread stall the bus thread, on a single CPU until RT throttling. `capacity`
// is the bound the producer sees, exactly.
template <typename T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity) : queue_(capacity), capacity_(capacity) {}

  // Takes `value` only when it returns true.
  bool try_push(T&& value) noexcept { return queue_.size_approx() < capacity_ && queue_.try_enqueue(std::move(value)); }
  bool try_push(const T& value) noexcept { return queue_.size_approx() < capacity_ && queue_.try_enqueue(value); }
  bool try_pop(T& out) noexcept { return queue_.try_dequeue(out); }
  [[nodiscard]] bool empty() const noexcept { return queue_.size_approx() == 0; }

 private:
  moodycamel::ReaderWriterQueue<T> queue_;
  std::size_t capacity_;
};

// The same with its capacity fixed at compile time, in one block of storage
// (a ring of the next power of two above it).
template <typename T, std::size_t Capacity>
class FixedSpscQueue {
  static_assert(Capacity > 0);

 public:
  FixedSpscQueue() : queue_(Capacity) {}

  // Takes `value` only when it returns true.
  bool try_push(T&& value) noexcept { return queue_.size_approx() < Capacity && queue_.try_enqueue(std::move(value)); }
  bool try_push(const T& value) noexcept { return queue_.size_approx() < Capacity && queue_.try_enqueue(value); }
  bool try_pop(T& out) noexcept { return queue_.try_dequeue(out); }
  [[nodiscard]] bool empty() const noexcept { return queue_.size_approx() == 0; }

 private:
  moodycamel::ReaderWriterQueue<T, std::bit_ceil(Capacity + 1)> queue_;
};

}  // namespace robstride::rt
