#pragma once

#include <atomic_queue/atomic_queue.h>

#include <cstddef>

namespace robstride::can {

// A bounded single-producer / single-consumer queue over Debian's atomic_queue
// (acquire/release per slot, so ThreadSanitizer can check its users). The
// library rounds its storage up; `capacity` is the bound the producer sees.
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

}  // namespace robstride::can
