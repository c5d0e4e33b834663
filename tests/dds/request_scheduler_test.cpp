// SPDX-License-Identifier: Apache-2.0
// Round robin across writers, a bounded number in flight per bus, order kept per writer.
#include <catch2/catch.hpp>

#include <vector>

#include "robstride/dds/request_scheduler.hpp"

using robstride::dds::RequestScheduler;

TEST_CASE("a writer's backlog does not sit ahead of another writer's next request") {
  RequestScheduler scheduler(1, 1);
  for (std::uint64_t tag = 1; tag <= 4; ++tag) {
    scheduler.enqueue({7, 0, tag});  // the flooder, first
  }
  scheduler.enqueue({9, 0, 100});  // the operator, after
  std::vector<std::uint64_t> order;
  while (scheduler.waiting() > 0) {
    const auto item = scheduler.next();
    REQUIRE(item);
    order.push_back(item->tag);
    CHECK_FALSE(scheduler.next());  // one in flight on the bus
    scheduler.finished(0);
  }
  CHECK(order == std::vector<std::uint64_t>{1, 100, 2, 3, 4});
}

TEST_CASE("each bus has its own room, and a full bus does not hold up another") {
  RequestScheduler scheduler(2, 1);
  scheduler.enqueue({1, 0, 10});
  scheduler.enqueue({1, 0, 11});
  scheduler.enqueue({2, 1, 20});
  const auto first = scheduler.next();
  const auto second = scheduler.next();
  REQUIRE(first);
  REQUIRE(second);
  CHECK(first->tag == 10);
  CHECK(second->tag == 20);
  CHECK_FALSE(scheduler.next());  // writer 1's next waits for bus 0
  scheduler.finished(0);
  CHECK(scheduler.next()->tag == 11);
}
