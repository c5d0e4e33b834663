// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/request_scheduler.hpp"

#include <algorithm>

namespace robstride::dds {

RequestScheduler::RequestScheduler(std::size_t buses, std::size_t in_flight_per_bus)
    : in_flight_per_bus_(std::max<std::size_t>(in_flight_per_bus, 1)), in_flight_(buses, 0) {}

void RequestScheduler::enqueue(const Item& item) {
  const auto it =
      std::find_if(queues_.begin(), queues_.end(), [&item](const Queue& q) { return q.writer == item.writer; });
  if (it != queues_.end()) {
    it->items.push_back(item);
    return;
  }
  queues_.push_back(Queue{item.writer, {item}});
}

std::optional<RequestScheduler::Item> RequestScheduler::next() {
  for (std::size_t looked = 0; looked < queues_.size(); ++looked) {
    const std::size_t k = (cursor_ + looked) % queues_.size();
    Queue& queue = queues_[k];
    // A writer's requests keep their order: only its oldest may go.
    const Item item = queue.items.front();
    if (item.bus >= in_flight_.size() || in_flight_[item.bus] >= in_flight_per_bus_) {
      continue;
    }
    ++in_flight_[item.bus];
    queue.items.pop_front();
    if (queue.items.empty()) {
      queues_.erase(queues_.begin() + static_cast<std::ptrdiff_t>(k));
      cursor_ = queues_.empty() ? 0 : k % queues_.size();
    } else {
      cursor_ = (k + 1) % queues_.size();
    }
    return item;
  }
  return std::nullopt;
}

void RequestScheduler::finished(std::size_t bus) {
  if (bus < in_flight_.size() && in_flight_[bus] > 0) {
    --in_flight_[bus];
  }
}

std::size_t RequestScheduler::waiting() const noexcept {
  std::size_t n = 0;
  for (const Queue& q : queues_) {
    n += q.items.size();
  }
  return n;
}

}  // namespace robstride::dds
