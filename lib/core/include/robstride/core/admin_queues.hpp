// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "robstride/core/admin.hpp"
#include "robstride/rt/spsc_queue.hpp"

namespace robstride::core {

// The hand-offs an admin operation crosses: requests from one non-real-time producer to the bus
// thread, results from the bus thread to one non-real-time consumer. Each side is a type of its
// own (AdminSubmitter, AdminResultReader, AdminBusSide), so a thread holds only what it may touch:
// every queue keeps exactly one writer and one reader. Fixed storage, wait-free on every side.
class AdminQueues {
 public:
  static constexpr std::size_t kRequestCapacity = 32;
  // Disables and clear-faults: they never wait behind the queue or the operation in progress.
  static constexpr std::size_t kUrgentCapacity = 8;
  // A reload's set_limits, one per motor: taken before anything else at every step, so lower limits
  // never wait behind an operation in progress or a full queue. Room for two reloads of the largest bus.
  static constexpr std::size_t kLiveCapacity = 64;
  static constexpr std::size_t kResultCapacity = 64;

  [[nodiscard]] static constexpr bool is_urgent(AdminOp op) noexcept {
    return op == AdminOp::disable || op == AdminOp::clear_fault;
  }
  [[nodiscard]] static constexpr bool is_live(AdminOp op) noexcept { return op == AdminOp::set_limits; }

 private:
  friend class AdminSubmitter;
  friend class AdminResultReader;
  friend class AdminBusSide;

  std::atomic<std::uint64_t> submitted_{0};  // orders handed out
  rt::FixedSpscQueue<AdminRequest, kRequestCapacity> requests_;
  rt::FixedSpscQueue<AdminRequest, kUrgentCapacity> urgent_;
  rt::FixedSpscQueue<AdminRequest, kLiveCapacity> live_;
  rt::FixedSpscQueue<AdminResult, kResultCapacity> results_;
};

// The producer's side (the one thread that holds the bus's inbox).
class AdminSubmitter {
 public:
  explicit AdminSubmitter(AdminQueues& queues) noexcept : queues_(&queues) {}

  // False when the queue is full. A disable or a clear-fault goes to its own queue and is acted on at
  // the next step, whatever else runs; an enable submitted before a disable of its motor (or an
  // e-stop) is then superseded, never carried out after it. A reload's set_limits has a queue of its
  // own too, applied at the next step. A request without an order takes the next.
  bool submit(AdminRequest request) noexcept {
    if (request.order == 0) {
      request.order = reserve_order();
    }
    if (AdminQueues::is_live(request.op)) {
      return queues_->live_.try_push(request);
    }
    return AdminQueues::is_urgent(request.op) ? queues_->urgent_.try_push(request)
                                              : queues_->requests_.try_push(request);
  }
  // Its place in the bus's order, for a request held back before submit() (the DDS intake's fair queue).
  std::uint64_t reserve_order() noexcept { return queues_->submitted_.fetch_add(1, std::memory_order_acq_rel) + 1; }

 private:
  AdminQueues* queues_;
};

// The consumer's side (the one thread that holds the bus's outbox).
class AdminResultReader {
 public:
  explicit AdminResultReader(AdminQueues& queues) noexcept : queues_(&queues) {}
  bool take(AdminResult& out) noexcept { return queues_->results_.try_pop(out); }

 private:
  AdminQueues* queues_;
};

// The bus thread's side.
class AdminBusSide {
 public:
  explicit AdminBusSide(AdminQueues& queues) noexcept : queues_(&queues) {}
  bool next_request(AdminRequest& out) noexcept { return queues_->requests_.try_pop(out); }
  bool next_urgent(AdminRequest& out) noexcept { return queues_->urgent_.try_pop(out); }
  bool next_live(AdminRequest& out) noexcept { return queues_->live_.try_pop(out); }
  // False when the consumer let the queue fill: the result is lost, and the caller counts it.
  bool emit(const AdminResult& result) noexcept { return queues_->results_.try_push(result); }
  // The newest order handed out: every request submitted so far has one at most this.
  [[nodiscard]] std::uint64_t orders_handed_out() const noexcept {
    return queues_->submitted_.load(std::memory_order_acquire);
  }

 private:
  AdminQueues* queues_;
};

}  // namespace robstride::core
