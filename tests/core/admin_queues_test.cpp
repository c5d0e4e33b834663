// SPDX-License-Identifier: Apache-2.0
// The admin hand-offs on their own: a producer thread, the bus thread and a consumer thread, each
// with only its side of the queues, lose nothing, reorder nothing and order every request.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "robstride/core/admin_queues.hpp"

using namespace robstride::core;

namespace {

constexpr std::uint64_t kRequests = 5000;

AdminRequest request(std::uint64_t tag) {
  AdminRequest r;
  r.tag = tag;
  r.op = tag % 5 == 0 ? AdminOp::disable : AdminOp::read_param;  // every fifth one urgent
  return r;
}

}  // namespace

TEST_CASE("admin queues: three threads, each on its side, every request ordered, every result delivered once") {
  AdminQueues queues;
  std::vector<std::uint64_t> orders_seen;
  std::vector<std::uint64_t> tags_seen;
  std::vector<std::uint64_t> results_seen;
  bool order_ahead_of_handed_out = false;  // Catch2 asserts on the test's thread only

  std::thread producer([&queues] {
    AdminSubmitter submit(queues);
    for (std::uint64_t tag = 1; tag <= kRequests; ++tag) {
      while (!submit.submit(request(tag))) {
        std::this_thread::yield();  // full: the bus thread has not taken the earlier ones yet
      }
    }
  });
  std::thread bus([&queues, &orders_seen, &tags_seen, &order_ahead_of_handed_out] {
    AdminBusSide side(queues);
    AdminRequest r;
    while (tags_seen.size() < kRequests) {
      const bool got = side.next_urgent(r) || side.next_request(r);
      if (!got) {
        std::this_thread::yield();
        continue;
      }
      order_ahead_of_handed_out = order_ahead_of_handed_out || r.order > side.orders_handed_out();
      orders_seen.push_back(r.order);
      tags_seen.push_back(r.tag);
      AdminResult result;
      result.tag = r.tag;
      while (!side.emit(result)) {
        std::this_thread::yield();  // the consumer is behind: in the engine this result would be counted lost
      }
    }
  });
  std::thread consumer([&queues, &results_seen] {
    AdminResultReader read(queues);
    AdminResult result;
    while (results_seen.size() < kRequests) {
      if (read.take(result)) {
        results_seen.push_back(result.tag);
      } else {
        std::this_thread::yield();
      }
    }
  });
  producer.join();
  bus.join();
  consumer.join();

  CHECK_FALSE(order_ahead_of_handed_out);
  REQUIRE(tags_seen.size() == kRequests);
  REQUIRE(results_seen == tags_seen);  // the results leave in the order the bus thread took the requests
  // Within each queue, first in first out, and the orders increase with the submissions: a request
  // submitted later has a later order (a refused submit takes one too, so they need not be dense).
  std::uint64_t last_urgent_tag = 0;
  std::uint64_t last_normal_tag = 0;
  std::vector<std::uint64_t> order_of_tag(kRequests + 1, 0);
  for (std::size_t i = 0; i < tags_seen.size(); ++i) {
    const std::uint64_t tag = tags_seen[i];
    std::uint64_t& last = tag % 5 == 0 ? last_urgent_tag : last_normal_tag;
    CHECK(tag > last);
    last = tag;
    order_of_tag[tag] = orders_seen[i];
  }
  for (std::uint64_t tag = 2; tag <= kRequests; ++tag) {
    CAPTURE(tag);
    CHECK(order_of_tag[tag] > order_of_tag[tag - 1]);
  }
}

TEST_CASE("admin queues: an order reserved before submit() is kept, full queues refuse, they do not grow") {
  AdminQueues queues;
  AdminSubmitter submit(queues);
  const std::uint64_t held = submit.reserve_order();
  AdminRequest late = request(1);
  late.order = held;
  std::size_t accepted = 0;
  while (submit.submit(request(2))) {
    ++accepted;
  }
  CHECK(accepted == AdminQueues::kRequestCapacity);
  AdminBusSide side(queues);
  AdminRequest first;
  REQUIRE(side.next_request(first));
  CHECK(first.order == held + 1);
  REQUIRE(submit.submit(late));
  AdminRequest r;
  while (side.next_request(r)) {
  }
  CHECK(r.order == held);  // queued last, it keeps the place it reserved first
  // The submit refused for the full queue took an order too: orders increase, they need not be dense.
  CHECK(side.orders_handed_out() == held + AdminQueues::kRequestCapacity + 1);
}
