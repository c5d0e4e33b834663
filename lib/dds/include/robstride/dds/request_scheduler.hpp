// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace robstride::dds {

// Which client request goes to its bus next: round robin across the writers
// that have one waiting, with at most `in_flight_per_bus` client requests on a
// bus at a time, so one writer's backlog never sits ahead of another writer's
// next request. Holds only tags; the bridge keeps the requests. Not
// thread-safe: the bridge calls it under one mutex.
class RequestScheduler {
 public:
  static constexpr std::size_t kDefaultInFlightPerBus = 2;

  struct Item {
    std::uint64_t writer = 0;
    std::size_t bus = 0;
    std::uint64_t tag = 0;
  };

  explicit RequestScheduler(std::size_t buses, std::size_t in_flight_per_bus = kDefaultInFlightPerBus);

  void enqueue(const Item& item);
  // The next request that may go to its bus now, counted in flight there; nothing when none may.
  std::optional<Item> next();
  // A request of `bus` ended (answered, refused by the bus, or forgotten): room for the next.
  void finished(std::size_t bus);
  [[nodiscard]] std::size_t waiting() const noexcept;

 private:
  struct Queue {
    std::uint64_t writer = 0;
    std::deque<Item> items;
  };
  std::size_t in_flight_per_bus_;
  std::vector<std::size_t> in_flight_;
  std::vector<Queue> queues_;  // writers with something waiting, in round-robin order
  std::size_t cursor_ = 0;     // the queue served next
};

}  // namespace robstride::dds
